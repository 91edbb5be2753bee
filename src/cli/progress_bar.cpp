#include "progress_bar.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace orthoset::cli {

bool ProgressBar::stderr_is_terminal() {
  return ::isatty(STDERR_FILENO) == 1;
}

namespace {

// Seconds of work before a bar appears: 1, or ORTHOSET_PROGRESS_DELAY_S (tests set 0).
std::chrono::steady_clock::duration draw_delay() {
  double seconds = 1.0;
  if (const char* env = std::getenv("ORTHOSET_PROGRESS_DELAY_S")) {
    char* end = nullptr;
    const double v = std::strtod(env, &end);
    if (end != env && v >= 0.0 && v < 3600.0) seconds = v;
  }
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(seconds));
}

}  // namespace

ProgressBar::ProgressBar(bool enabled)
    : enabled_(enabled), start_(std::chrono::steady_clock::now()), last_draw_(start_), delay_(draw_delay()) {}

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
  if (now - start_ < delay_) return;                                 // quick jobs stay silent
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
