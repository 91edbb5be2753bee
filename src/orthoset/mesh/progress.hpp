// Progress reporting from long-running core algorithms, without the core knowing about terminals.
// An algorithm calls report(fraction, stage) from the thread that called it; the CLI draws a bar.
#pragma once

#include <functional>
#include <string_view>

namespace orthoset {

/// fraction in [0, 1]; stage is a short human-readable label ("welding", "region growing").
using ProgressCallback = std::function<void(double fraction, std::string_view stage)>;

/// Calls cb when it is set; algorithms take `const ProgressCallback& = {}` in their options.
inline void report(const ProgressCallback& cb, double fraction, std::string_view stage) {
  if (cb) cb(fraction, stage);
}

}  // namespace orthoset
