#include "progress_bar.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace orthoset::cli {

bool ProgressBar::stderr_is_terminal() {
  return ::isatty(STDERR_FILENO) == 1;
}

ProgressBar::ProgressBar(bool enabled)
    : enabled_(enabled), start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

ProgressBar::~ProgressBar() {
  finish();
}

ProgressCallback ProgressBar::callback() {
  if (!enabled_) return {};
  return [this](double fraction, std::string_view stage) { update(fraction, stage); };
}

void ProgressBar::update(double fraction, std::string_view stage) {
  using namespace std::chrono_literals;
  const auto now = std::chrono::steady_clock::now();
  if (now - start_ < 1s) return;                                     // quick jobs stay silent
  if (drawn_ && now - last_draw_ < 100ms && fraction < 1.0) return;  // ~10 redraws a second
  last_draw_ = now;
  drawn_ = true;
  const double f = std::clamp(fraction, 0.0, 1.0);
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(f * kWidth + 0.5);
  const std::string bar =
      std::string(static_cast<size_t>(filled), '#') + std::string(static_cast<size_t>(kWidth - filled), '-');
  fmt::print(stderr, "\r\033[K[{}] {:3.0f}% {}", bar, 100.0 * f, stage);
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (!drawn_) return;
  fmt::print(stderr, "\r\033[K");
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace orthoset::cli
