#pragma once
// The PDR core (the paper's "black box", section 1.1): one IMU sample in at a time,
// footfall events out. Streaming and causal; the only look-ahead is half the zero-velocity
// detector's window, by which the navigation solution lags the newest sample.
//
//   sample -> TimestampGuard [-> GapBridge after a gap] -> InitialAlignment (once) -> window
//          -> ZeroVelocityDetector -> Strapdown + ErrorStateFilter propagate
//          -> ZUPT/ZARU while still -> Footfall
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "pdrnav/core/error_state_filter.hpp"
#include "pdrnav/core/footfall.hpp"
#include "pdrnav/core/gap_bridge.hpp"
#include "pdrnav/core/imu_sample.hpp"
#include "pdrnav/core/initial_alignment.hpp"
#include "pdrnav/core/navigated_sample.hpp"
#include "pdrnav/core/pdr_parameters.hpp"
#include "pdrnav/core/strapdown.hpp"
#include "pdrnav/core/timestamp_guard.hpp"
#include "pdrnav/core/zero_velocity_detector.hpp"

namespace pdrnav {

struct PdrStats {
  std::uint64_t samples_in = 0;         // everything pushed
  std::uint64_t samples_navigated = 0;  // integrated by the strapdown
  std::uint64_t still_samples = 0;      // zero-velocity updates applied
  std::uint64_t footfalls = 0;
  std::uint64_t saturated_samples = 0;  // gyro at its range limit
  std::uint64_t accel_saturated_samples = 0;  // accelerometer at its range limit
  std::uint64_t slow_motions = 0;       // stances ended because the foot moved slowly (not still)
  std::uint64_t gate_yields = 0;        // stances taken against the velocity gate: the INS had lost its velocity
  std::uint64_t alignment_restarts = 0;
  // Gaps in the samples bridged with the walker's last stride (gap_bridge.hpp), how long they
  // were in all, and the footfalls whose stride holds bridged samples (Footfall::bridged).
  std::uint64_t gaps_bridged = 0;
  double bridged_s = 0.0;
  std::uint64_t bridged_footfalls = 0;
  double aligned_at_t = 0.0;
  bool aligned_in_motion = false;       // on a walking stance (the log starts in motion), not in a rest
  double distance_m = 0.0;              // horizontal path length between footfalls
  double rolling_height_m = 0.0;        // estimate at the end (error_state_filter.hpp)
  double rolling_height_sigma_m = 0.0;
  // The filter's sensor-bias estimates (body FLU; docs/conventions.md), with their 1-sigma, at
  // the end and, for the gyro, at the first footfall: what the stances taught the filter after
  // the start rest (docs/accuracy.md, "Where the vertical bias is learnt").
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias_sigma_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d first_footfall_gyro_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_sigma_mps2 = Eigen::Vector3d::Zero();
  TimingStats timing;
};

class PdrCore {
 public:
  explicit PdrCore(const PdrParameters& params = {});

  // Feeds one sample. Returns true when it completed a footfall (see footfall()). Throws
  // SampleTimeError (timestamp_guard.hpp) on timestamps it cannot navigate on.
  bool push(const ImuSample& sample);
  // End of input: processes the samples still inside the detector window. Returns true when
  // that closed a last stance (see footfall()).
  bool finish();

  const Footfall& footfall() const { return footfall_; }
  // Keep the navigated samples of each stride (for the heading aids; off by default). A
  // stride longer than max_samples keeps its first max_samples (the rest are counted).
  void record_stride_samples(bool on, std::size_t max_samples = 65536);
  // The samples of the stride footfall() closed: after the previous footfall, up to and
  // including its last stance sample. Valid until the next push() or finish().
  std::span<const NavigatedSample> footfall_samples() const {
    return std::span<const NavigatedSample>(stride_.data(), stride_split_);
  }
  // Samples a stride could not keep (record_stride_samples' max_samples).
  std::uint64_t samples_not_recorded() const { return samples_not_recorded_; }
  bool aligned() const { return aligned_; }
  const NavState& state() const { return ins_.state(); }
  const ErrorStateFilter& filter() const { return filter_; }
  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }
  const Eigen::Vector3d& accel_bias() const { return accel_bias_; }
  // The sensor's estimated height above the rolling contact of the sole (error_state_filter.hpp).
  double rolling_height() const { return rolling_height_; }
  // Last detector decision (for diagnostics and tests).
  const ZeroVelocityDetector::Decision& last_decision() const { return decision_; }
  PdrStats stats() const;
  const PdrParameters& parameters() const { return params_; }

 private:
  struct Pending {
    ImuSample s;
    double dt = 0.0;
    bool bridged = false;  // made by the GapBridge, not measured
  };
  void start(const AlignmentResult& a);
  // Throws SampleTimeError once the log's first intervals show a rate below timing.min_rate_hz.
  void check_rate();
  // One sample after the alignment: detector window, then the window's centre is navigated.
  bool navigate(const ImuSample& sample, double dt, bool bridged = false);
  // The samples after a gap are in: queues the bridge's samples and them (gap_bridge.hpp).
  void close_gap();
  // The attitude variance the bridge's guess of filled_ over gap_s deserves.
  void inflate_for_bridge(double gap_s);
  // Navigates the queue until a sample closes a footfall (one footfall per push()).
  bool drain();
  bool process(const Pending& p, bool still);
  void inflate_for_clipping(const Pending& p);
  // True when an accelerometer axis is at its range limit (FilterParameters::accel_saturation_mps2).
  bool accel_clipped(const ImuSample& s) const;
  void inflate_for_accel_clipping(const Pending& p, bool clipped);
  bool velocity_consistent_with_rest() const;
  bool velocity_gate_yields(double t);
  bool bridge_landing();
  void note_landing();
  // standing: the correction was made while the walker stood (counted as a rest correction).
  void apply(const ErrorStateFilter::Vector& dx, bool standing = false);
  void accumulate_stance(const Pending& p, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel);
  // The velocity error the sampling may hide this step, for the velocity gate.
  void note_unresolved_motion(const Eigen::Vector3d& accel, double dt);
  // One zero angular rate update per block of a rest (FilterParameters::zaru_block_s).
  void accumulate_rest_rate(const Pending& p, const Eigen::Vector3d& gyro, bool standing);
  void end_rest_rate();  // the rest is over: its block and its block variances go
  void record(const Pending& p, bool still);
  // A "stance" in which the foot moves slowly (DetectorParameters::stance_motion_window_s).
  bool moving_in_stance(const Pending& p);
  void note_stance_update(const Pending& p, const ErrorStateFilter::Vector& dx);
  void take_back_stance_updates();
  // next_stride: the sample being processed is not part of the stance and starts the next stride.
  bool close_stance(bool next_stride);

  PdrParameters params_;
  TimestampGuard clock_;
  GapBridge bridge_;
  std::deque<Pending> backlog_;      // bridged samples and the real one after them, to navigate
  bool gap_open_ = false;            // a gap ended: collecting the samples after it
  std::vector<Pending> after_gap_;   // ... those samples
  std::vector<ImuSample> filled_, after_samples_;  // scratch for the bridge
  bool stride_bridged_ = false;      // the open stride holds bridged samples
  bool seam_ahead_ = false;          // the backlog holds bridged samples, real ones after them
  bool bridge_seam_ = false;         // real samples follow bridged ones, no footfall since
  InitialAlignment alignment_;
  bool aligned_ = false;
  bool rate_checked_ = false;
  std::vector<double> first_log_steps_;  // the log's first intervals, for check_rate()
  Eigen::Vector3d rest_position_correction_ = Eigen::Vector3d::Zero();  // since the last footfall
  double rest_heading_correction_ = 0.0;
  std::optional<ZeroVelocityDetector> detector_;
  Strapdown ins_;
  ErrorStateFilter filter_;
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_ = Eigen::Vector3d::Zero();
  double rolling_height_ = 0.0;

  // Detector window: samples in a ring, corrected gyro/accel mirrored (each written at i and
  // i + W) so any window is one contiguous run.
  int window_ = 0;
  std::vector<Pending> ring_;
  std::vector<Eigen::Vector3d> ring_gyro_, ring_accel_;
  std::uint64_t pushed_ = 0;
  ZeroVelocityDetector::Decision decision_;
  // The stance's updates over the last stance_motion_window_s (after kStanceSettleS).
  struct MotionStep {
    ErrorStateFilter::Vector dx = ErrorStateFilter::Vector::Zero();
    double t = 0.0;
  };
  // A stance's first updates remove what the swing left (its velocity error, the foot's
  // last motion): that is what they are for, not a sign of motion.
  static constexpr double kStanceSettleS = 0.1;
  std::vector<MotionStep> motion_ring_;
  std::size_t motion_next_ = 0, motion_filled_ = 0;
  Eigen::Vector3d motion_sum_ = Eigen::Vector3d::Zero();  // of their velocity corrections
  double motion_window_t0_ = 0.0;

  // Previous navigated sample (bias-corrected).
  Eigen::Vector3d prev_gyro_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d prev_accel_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d prev2_accel_ = Eigen::Vector3d::Zero();
  double swing_integration_var_ = 0.0; // since the last stance sample (note_unresolved_motion)
  double nav_t_ = 0.0;

  std::uint32_t clip_run_[3] = {0, 0, 0};  // consecutive clipped samples per gyro axis
  std::uint32_t accel_clip_run_ = 0;       // consecutive samples with a clipped accelerometer axis

  // The rest's current zero yaw-rate block (bias-corrected gyro about the vertical).
  struct RestRateBlock {
    std::uint32_t n = 0;
    double t0 = 0.0;
    double sum = 0.0, sum_sq = 0.0;  // of the vertical rate
  };
  RestRateBlock rest_block_;
  // The rest's blocks' sample variances so far (the latest kZaruVarianceMemory): their median
  // is the standing foot's noise, below which no block is weighted (accumulate_rest_rate).
  std::vector<double> rest_block_variances_;
  std::vector<double> median_scratch_;

  // The open stance.
  bool in_stance_ = false;
  std::uint32_t stance_n_ = 0;
  double stance_t0_ = 0.0, stance_t1_ = 0.0;
  Eigen::Vector3d stance_f_ = Eigen::Vector3d::Zero(), stance_m_ = Eigen::Vector3d::Zero();
  double stance_wz_ = 0.0;
  std::uint32_t stance_mag_n_ = 0;
  NavState stance_end_;

  Footfall footfall_;
  bool have_footfall_ = false;
  // Landing velocity errors the INS showed since the gate last had to yield (m^2/s^2, 0 until
  // then): the gate's variance admits them, so a log whose every swing ends with such an
  // error (clipped, aliased) is gated against its own errors, not refused stride after stride.
  double gate_landing_var_ = 0.0;
  bool gate_yield_pending_ = false;  // the gate yielded; counted when the stance begins
  // Navigated samples of the current stride (record_stride_samples).
  bool record_ = false;
  std::size_t record_max_ = 0;
  std::vector<NavigatedSample> stride_;
  std::size_t stride_split_ = 0;  // the closed footfall's samples are stride_[0, stride_split_)
  bool split_pending_ = false;    // drop them before the next sample
  std::uint64_t samples_not_recorded_ = 0;
  double last_yaw_enu_ = 0.0;
  PdrStats stats_;
};

}  // namespace pdrnav
