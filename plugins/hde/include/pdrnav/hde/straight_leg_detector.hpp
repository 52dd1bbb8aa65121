#pragma once
// Straight-leg detection over the recent strides (HDE's precondition: Borenstein & Ojeda
// correct only while the walker goes straight; Jimenez et al.'s iHDE adds that curved paths
// must be recognised as such). A leg is the current run of strides that
//  - are long enough (standing and shuffling give short strides whose direction is noise),
//  - follow each other without a long stance or a rest correction in between,
//  - agree in direction: the last `window_strides` lie within `spread` of their mean (turns),
//  - turn no more than the gyro drift can explain: a line fit of the walked direction against
//    time over the last `curvature_window_m`. At a steady pace a bend and a drift look alike
//    (a 300-m bend at 1.3 m/s turns 890 deg/h); only their size tells them apart, so the
//    fitted trend is tested against the drift rate the filter knew when the run began, with
//    that estimate's uncertainty (grown by the drift's random walk since) and the fit's own.
// Directions are PDR-frame compass radians; a rest correction rotates that frame, which is
// why a rest ends the leg.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>

namespace pdrnav::hde {

struct StraightLegParams {
  std::size_t window_strides = 4;
  double spread_rad = 0.0;            // largest deviation of a window stride from the window mean
  double min_stride_m = 0.0;          // shorter strides break the leg
  double max_stride_interval_s = 0.0;  // a longer stance breaks it (the walker stood)
  double stride_sigma_rad = 0.0;      // 1 sigma of one stride's direction (the fit's noise)
  double curvature_sigmas = 3.0;      // significance of the fitted turn beyond the drift
  double curvature_window_m = 0.0;    // trailing distance the turn is fitted over
  double drift_walk_rad_s_sqrt_s = 0.0;  // how fast the drift rate may wander (the filter's)
};

struct LegStride {
  std::uint64_t id = 0;    // running number of accepted strides
  double t_s = 0.0;
  double direction_rad = 0.0;  // PDR frame, unwrapped along the run
  double length_m = 0.0;
  double distance_m = 0.0;     // along the run, at this stride's end
};

enum class LegBreak { none, short_stride, standing, rest, turn, curve };
const char* to_string(LegBreak b);

// Where a leg that ended on a curve began to bend: the index of its last stride before the
// bend, by the least-squares hinge (constant direction, then a constant curvature against
// distance); -1 when it bent from its start.
long bend_start(const std::deque<LegStride>& leg);

class StraightLegDetector {
 public:
  explicit StraightLegDetector(const StraightLegParams& p);

  // One footfall's stride: PDR-frame compass direction and length, the time since the last
  // footfall, whether the PDR made a rest correction, and the filter's drift rate (rad/s,
  // dc/dt) with its variance. The turn test uses the values of the run's first stride: a
  // drift learned from the run's own strides could explain a bend away. Returns why the
  // previous run ended at this stride (none: it goes on, or there was none).
  LegBreak add(double t_s, double direction_rad, double length_m, double dt_s, bool rest, double drift_rad_s,
               double drift_variance);
  void reset() { run_.clear(); }
  // From now on the turn test measures the trend against this drift (rad/s) and variance,
  // which already hold the drift's wander up to now, instead of the run's first stride's:
  // for a caller whose drift comes from strides outside the test's window (straight-path
  // mode's confirmed filter), so that a long run's test does not keep the uncertainty of
  // its start (a tunnel portal's prior: 95 deg/h, enough to hide a 900-m bend).
  void update_reference_drift(double drift_rad_s, double drift_variance);

  const StraightLegParams& params() const { return p_; }
  const std::deque<LegStride>& run() const { return run_; }
  // The run that the last add() ended (its strides before the one that ended it); empty when
  // that add() ended none.
  const std::deque<LegStride>& ended_leg() const { return ended_; }
  bool straight() const { return run_.size() >= p_.window_strides; }
  // The last fit's turn beyond the drift as a curvature (rad/m, clockwise-positive) and its
  // standard error (fit and drift uncertainty); NaN if none.
  double curvature_rad_m() const { return curvature_; }
  double curvature_sigma_rad_m() const { return curvature_se_; }

 private:
  bool window_spread_ok() const;
  void set_reference_drift(double drift_rad_s, double drift_variance, double t_s);
  bool curved();
  StraightLegParams p_;
  std::deque<LegStride> run_;
  std::deque<LegStride> ended_;
  std::uint64_t next_id_ = 0;
  double run_drift_ = 0.0;  // drift estimate when the run began (or the caller's reference)
  double run_drift_variance_ = 0.0;
  double run_drift_t_ = 0.0;  // when it held: the drift wanders from then on
  double curvature_;
  double curvature_se_;
};

}  // namespace pdrnav::hde
