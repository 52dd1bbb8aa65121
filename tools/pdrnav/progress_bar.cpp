#include "progress_bar.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pdrnav::cli {

ProgressBar::ProgressBar(std::string label, bool enabled)
    : label_(std::move(label)),
      enabled_(enabled && isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

ProgressBar::~ProgressBar() { done(); }

void ProgressBar::update(double fraction) {
  fraction_ = std::clamp(std::isfinite(fraction) ? fraction : 0.0, 0.0, 1.0);
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && fraction_ < 1.0 && now - last_ < std::chrono::milliseconds(100)) return;
  draw(now);
}

void ProgressBar::draw(std::chrono::steady_clock::time_point now) {
  last_ = now;
  constexpr int kWidth = 40;
  const int filled = static_cast<int>(fraction_ * kWidth);
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::string bar(filled, '#');
  bar.resize(kWidth, '-');
  // The ETA is a straight-line extrapolation; before 1 % or 1 s it would only be noise.
  char eta[32] = "";
  if (fraction_ >= 0.01 && fraction_ < 1.0 && elapsed >= 1.0)
    std::snprintf(eta, sizeof eta, ", ETA %.0f s", elapsed * (1.0 - fraction_) / fraction_);
  std::fprintf(stderr, "\r\033[K%s [%s] %5.1f%%  %.1f s%s", label_.c_str(), bar.c_str(), 100.0 * fraction_, elapsed, eta);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::wipe() {
  if (!drawn_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  drawn_ = false;
}

void ProgressBar::log(const std::string& line) {
  const bool redraw = drawn_;
  wipe();
  std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
  if (redraw) draw(std::chrono::steady_clock::now());
}

void ProgressBar::done() { wipe(); }

}  // namespace pdrnav::cli
