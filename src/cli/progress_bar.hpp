// A progress bar on stderr for orthoset::ProgressCallback, drawn only when stderr is a terminal and
// the work has run for more than about a second (ORTHOSET_PROGRESS_DELAY_S overrides the delay);
// silent otherwise (pipes, files, CI logs).
#pragma once

#include <chrono>
#include <string>

#include "orthoset/mesh/progress.hpp"

namespace orthoset::cli {

class ProgressBar {
 public:
  /// enabled: draw at all (default: stderr is a terminal).
  explicit ProgressBar(bool enabled = stderr_is_terminal());
  ~ProgressBar();  ///< ends the line when a bar was drawn
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// The callback to hand to an algorithm's options; valid while this object lives.
  ProgressCallback callback();
  /// Erases the bar (before printing results).
  void finish();

  static bool stderr_is_terminal();

 private:
  void update(double fraction, std::string_view stage);

  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
  std::chrono::steady_clock::duration delay_;
};

}  // namespace orthoset::cli
