#pragma once
// Turns raw log timestamps into integration steps. Real logs repeat timestamps (x-io: a row
// bunched behind a late one), duplicate rows, skip samples and occasionally step back.
// A virtual clock absorbs jitter: each accepted sample advances it by the time elapsed since
// the clock, bounded below by min_dt_fraction x nominal dt, so a repeated timestamp still
// integrates its sample and total time is conserved. Gaps and reversals are counted.
#include <cstdint>

#include "pdrnav/core/imu_sample.hpp"
#include "pdrnav/core/pdr_parameters.hpp"

namespace pdrnav {

struct TimingStats {
  std::uint64_t duplicate_rows = 0;      // identical to the previous row: dropped
  std::uint64_t repeated_timestamps = 0; // dt = 0 with new data: integrated at the minimum step
  std::uint64_t gaps = 0;                // forward steps longer than max_gap_s
  double longest_gap_s = 0.0;
  std::uint64_t time_reversals = 0;      // timestamps going backwards: dropped
};

class TimestampGuard {
 public:
  explicit TimestampGuard(const TimingParameters& params) : params_(params) {}

  // Returns the step to integrate up to this sample (< 0: drop the sample). The first
  // sample returns 0.
  double step(const ImuSample& s);
  void set_nominal_dt(double dt) { nominal_dt_ = dt; }
  double nominal_dt() const { return nominal_dt_; }
  const TimingStats& stats() const { return stats_; }

 private:
  TimingParameters params_;
  TimingStats stats_;
  bool started_ = false;
  double last_t_ = 0.0;     // last accepted raw timestamp
  double clock_ = 0.0;      // virtual clock
  double nominal_dt_ = 0.0; // 0 until known: steps are then the raw dt
  ImuSample last_;
};

}  // namespace pdrnav
