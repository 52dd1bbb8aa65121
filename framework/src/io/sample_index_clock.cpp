#include "pdrnav/io/sample_index_clock.hpp"

#include <algorithm>
#include <bit>

namespace pdrnav {

namespace {
// Indices a double holds exactly (the reader refuses larger ones).
constexpr double kMaxExact = 9007199254740992.0;  // 2^53
// A wrap may lose a few packets; one that would have lost more than this was a restart.
constexpr double kMaxWrapLoss_s = 0.25;
}  // namespace

double SampleIndexClock::time_of(double index) {
  if (!started_) {
    started_ = true;
    last_index_ = continued_ = index;
    return index / rate_hz_;
  }
  double step = index - last_index_;
  if (step < 0.0) {
    if (step >= -kLateRows) return (continued_ + step) / rate_hz_;  // late: not the newest
    ++stats_.wraps;
    // A wrap of an unsigned counter: it would have reached the next power of two above the
    // last index. A "wrap" that would have lost more than kMaxWrapLoss_s was a restart.
    double across = 1.0;
    if (last_index_ >= 0.0 && last_index_ < kMaxExact / 2 && index >= 0.0) {
      const double modulus =
          static_cast<double>(std::bit_ceil(static_cast<std::uint64_t>(last_index_) + 1));
      const double ahead = index + modulus - last_index_;
      if (ahead >= 1.0 && ahead <= std::max(1.0, kMaxWrapLoss_s * rate_hz_)) across = ahead;
    }
    step = across;
  }
  if (step > 1.0) {
    ++stats_.skips;
    stats_.missing += static_cast<std::uint64_t>(step - 1.0);
  }
  last_index_ = index;
  continued_ += step;
  return continued_ / rate_hz_;
}

}  // namespace pdrnav
