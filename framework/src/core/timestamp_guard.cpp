#include "pdrnav/core/timestamp_guard.hpp"

#include <algorithm>

namespace pdrnav {

double TimestampGuard::step(const ImuSample& s) {
  if (!started_) {
    started_ = true;
    last_t_ = clock_ = s.t;
    last_ = s;
    return 0.0;
  }
  const double raw_dt = s.t - last_t_;
  if (raw_dt < 0.0) {
    ++stats_.time_reversals;
    return -1.0;
  }
  if (raw_dt == 0.0 && s.gyro == last_.gyro && s.accel == last_.accel && s.mag == last_.mag) {
    ++stats_.duplicate_rows;
    return -1.0;
  }
  last_ = s;
  last_t_ = s.t;
  if (raw_dt > params_.max_gap_s) {
    ++stats_.gaps;
    stats_.longest_gap_s = std::max(stats_.longest_gap_s, raw_dt);
    clock_ = s.t;  // resynchronise: the samples of a gap are gone, not late
    return std::min(raw_dt, params_.max_step_s);
  }
  if (raw_dt == 0.0) ++stats_.repeated_timestamps;
  if (nominal_dt_ <= 0.0) {
    clock_ = s.t;
    return raw_dt;
  }
  const double dt = std::clamp(s.t - clock_, params_.min_dt_fraction * nominal_dt_, params_.max_gap_s);
  clock_ += dt;
  return dt;
}

}  // namespace pdrnav
