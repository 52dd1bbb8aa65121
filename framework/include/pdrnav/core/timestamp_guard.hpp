#pragma once
// Turns raw log timestamps into integration steps. Real logs repeat timestamps (x-io: a row
// bunched behind a late one), duplicate rows, skip samples and occasionally step back.
// A virtual clock absorbs jitter: each accepted sample advances it by the time elapsed since
// the clock, bounded below by min_dt_fraction x nominal dt, so a repeated timestamp still
// integrates its sample and total time is conserved. Gaps and reversals are counted.
//
// A clock that jumps back by clock_jump_s or more (a logger restarted, a clock stepped by
// NTP/GPS) is not a late row: dropping everything until the old time comes round again would
// drop the rest of the walk. It starts a new segment: from there on the samples are shifted
// by the jump (plus one nominal step) so that navigation time stays continuous and the
// track goes on. A single stray row that jumps back and is followed by rows on the old clock
// is recognised when the old clock resumes, and the shift is undone.
#include <cstdint>
#include <stdexcept>

#include "pdrnav/core/imu_sample.hpp"
#include "pdrnav/core/pdr_parameters.hpp"

namespace pdrnav {

// Timestamps the core cannot navigate on (precision lost in a double, a rate too low for
// zero-velocity navigation). The driver adds the file and line.
class SampleTimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ClockJump {
  double at_t = 0.0;      // navigation time of the first sample after the jump, s
  double log_t = 0.0;     // its timestamp in the log, s
  double jump_s = 0.0;    // how far the log's clock stepped back (positive), s
};

struct TimingStats {
  std::uint64_t duplicate_rows = 0;      // identical to the previous row: dropped
  std::uint64_t repeated_timestamps = 0; // dt = 0 with new data: integrated at the minimum step
  std::uint64_t gaps = 0;                // forward steps longer than max_gap_s
  double longest_gap_s = 0.0;
  std::uint64_t time_reversals = 0;      // timestamps going back less than clock_jump_s: dropped
  std::uint64_t clock_jumps = 0;         // jumps back of clock_jump_s or more: new segments
  std::uint64_t stray_rows = 0;          // single rows off the clock, undone when it resumed
  ClockJump first_jump;                  // the first of clock_jumps
  double time_shift_s = 0.0;             // shift of the log time at the end (sum of the jumps)
};

class TimestampGuard {
 public:
  // Beyond this a double's step (2^-16 s ~ 15 us) is over 1.5 % of a 1 kHz sample interval:
  // integration steps would be quantised. Such timestamps are an error, not data.
  static constexpr double kMaxPreciseTime_s = 68719476736.0;  // 2^36 s, 2177 years

  explicit TimestampGuard(const TimingParameters& params) : params_(params) {}

  // Returns the step to integrate up to this sample (< 0: drop the sample); the first sample
  // returns 0. Rewrites s.t to the navigation time (the log time plus the shift of the clock
  // jumps so far). Throws SampleTimeError on a timestamp that is not finite or too large
  // to hold its sample interval.
  double step(ImuSample& s);
  void set_nominal_dt(double dt) { nominal_dt_ = dt; }
  double nominal_dt() const { return nominal_dt_; }
  // The log's own interval before the last accepted sample (before any gap clamping; 0 for
  // the first sample and after a clock jump).
  double last_log_step() const { return last_log_step_; }
  // The last accepted sample came after a gap (a forward step longer than max_gap_s).
  bool last_step_was_gap() const { return last_was_gap_; }
  const TimingStats& stats() const { return stats_; }

 private:
  double nominal_or(double fallback) const { return nominal_dt_ > 0 ? nominal_dt_ : fallback; }

  TimingParameters params_;
  TimingStats stats_;
  bool started_ = false;
  double last_t_ = 0.0;     // last accepted navigation time
  double last_log_t_ = 0.0; // its log timestamp
  double clock_ = 0.0;      // virtual clock
  double nominal_dt_ = 0.0; // 0 until known: steps are then the raw dt
  double shift_ = 0.0;      // navigation time - log time
  double last_log_step_ = 0.0;
  bool last_was_gap_ = false;
  // Before the latest jump, for a stray row: the shift and the log time the old clock was at.
  double shift_before_jump_ = 0.0;
  double log_t_before_jump_ = 0.0;
  std::uint64_t rows_since_jump_ = 0;
  ImuSample last_;
};

}  // namespace pdrnav
