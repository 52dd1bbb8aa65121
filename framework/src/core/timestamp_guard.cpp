#include "pdrnav/core/timestamp_guard.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pdrnav {

namespace {
// A jump back followed within this many rows by the old clock was one stray row (or a few).
constexpr std::uint64_t kStrayRows = 8;
}  // namespace

double TimestampGuard::step(ImuSample& s) {
  if (!std::isfinite(s.t)) throw SampleTimeError("timestamp is not a finite number");
  if (std::abs(s.t) >= kMaxPreciseTime_s) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "timestamp %.6g s is too large: a double resolves it only to %.3g s, too coarse for sample "
                  "intervals (is the time column in the profile's unit? subtract the epoch)",
                  s.t, std::nextafter(std::abs(s.t), INFINITY) - std::abs(s.t));
    throw SampleTimeError(buf);
  }
  const double log_t = s.t;
  last_log_step_ = 0.0;
  last_was_gap_ = false;
  if (!started_) {
    started_ = true;
    last_t_ = clock_ = s.t;
    last_log_t_ = log_t;
    last_ = s;
    return 0.0;
  }
  if (stats_.clock_jumps && rows_since_jump_ < kStrayRows) {
    ++rows_since_jump_;
    const double on_old_clock = log_t - log_t_before_jump_;
    if (on_old_clock > 0.0 && on_old_clock < params_.clock_jump_s) {
      // The old clock resumed: the "jump" was stray rows, which were integrated at the
      // nominal step. Undo the shift; this row steps from the last one by at least the minimum.
      --stats_.clock_jumps;
      stats_.stray_rows += rows_since_jump_;  // the jump row and any after it
      if (stats_.clock_jumps == 0) stats_.first_jump = ClockJump{};
      shift_ = shift_before_jump_;
      rows_since_jump_ = kStrayRows;
      const double t = log_t + shift_;
      // Bounded like any step: the old clock may resume after a gap too.
      const double dt = std::clamp(t - last_t_, params_.min_dt_fraction * nominal_or(0.0), params_.max_step_s);
      s.t = last_t_ = clock_ = std::max(t, last_t_);
      stats_.time_shift_s = shift_;
      last_log_t_ = log_t;
      last_ = s;
      return dt;
    }
  }
  s.t = log_t + shift_;
  const double raw_dt = s.t - last_t_;
  if (raw_dt <= -params_.clock_jump_s) {
    // A new segment: this sample follows the last one by one nominal step.
    const double step = nominal_or(std::min(params_.max_gap_s, params_.max_step_s));
    shift_before_jump_ = shift_;
    log_t_before_jump_ = last_log_t_;
    rows_since_jump_ = 0;
    shift_ += -raw_dt + step;
    if (stats_.clock_jumps++ == 0) stats_.first_jump = ClockJump{last_t_ + step, log_t, step - raw_dt};
    stats_.time_shift_s = shift_;
    s.t = log_t + shift_;
    last_t_ = clock_ = s.t;
    last_log_t_ = log_t;
    last_ = s;
    return step;
  }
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
  last_log_t_ = log_t;
  last_log_step_ = raw_dt;
  if (raw_dt > params_.max_gap_s) {
    ++stats_.gaps;
    last_was_gap_ = true;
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
