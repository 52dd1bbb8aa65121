#pragma once
// The heading Kalman filter of paper section 4.2 (Eqs. 16-22): state [heading, bias],
// predicted with the PDR heading increment at each footfall and corrected with the
// magnetometer heading while the disturbance flag is down (the caller decides; see
// DisturbanceDetector).
//
// Signs (docs/conventions.md): heading is compass, clockwise from north, in [0, 2pi);
// increments are clockwise-positive. The bias is the residual rate the PDR heading gains per
// second beyond the true turn, clockwise-positive ("what the sensor adds": for a level foot
// it is minus the residual body-z gyro bias, z being up). Hence Eq. 17's minus sign:
//   heading_{k+1} = heading_k - dt * bias_k + dPsi_PDR.
#include <cstdint>

#include <Eigen/Core>

namespace pdrnav::magnetometer {

struct HeadingFilterParams {
  // Heading random walk: the gyro's angle random walk squared (nIMU 4.2 deg/sqrt(h)
  // -> 4.9e-3 deg^2/s).
  double heading_process_noise_deg2_s = 4.9e-3;
  // A turn costs a foot-mounted MEMS INS about this fraction of its angle (the gyros' scale
  // factor, 0.1-0.5 % on datasheets, and the foot's swing through the turn), as HDE's
  // turn_noise_pct says: each prediction adds (fraction x turn)^2 to the heading's variance.
  // The paper's heading noise is white in time only, so after a U-turn the filter held its
  // pre-turn certainty and let the readings take the turn's error out at its steady pace.
  double turn_noise_fraction = 0.01;
  // Bias random walk (rate of change of the bias), deg/s per sqrt(s).
  double bias_random_walk_deg_s_sqrt_s = 1e-4;
  // Initial bias standard deviation (nIMU bias drift 80 deg/h = 0.022 deg/s).
  double bias_prior_sigma_deg_s = 0.022;
  // Magnetometer heading noise after calibration (R, Eq. 20).
  double mag_heading_sigma_deg = 1.5;
  // Innovation gate: reject when nu^2 / S exceeds this (chi-square, 1 dof; 10.83 = p 0.001).
  bool gate_enabled = true;
  double gate_chi2 = 10.83;
  // After this many consecutive rejections the next measurement is applied anyway, with the
  // heading variance inflated by the innovation squared, so a wrongly confident state cannot
  // lock the magnetometer out for good (0: never).
  std::uint32_t gate_max_consecutive_rejections = 10;
};

enum class UpdateOutcome {
  applied,          // Eqs. 19-22 applied
  seeded,           // the first measurement of an unseeded filter became the heading
  rejected,         // innovation gate
  forced,           // applied despite the gate (too many consecutive rejections)
  invalid,          // non-finite or non-positive variance: ignored
};

struct HeadingFilterStatistics {
  std::uint64_t predictions = 0;
  std::uint64_t updates_applied = 0;  // including forced
  std::uint64_t gate_rejections = 0;
  std::uint64_t forced_updates = 0;
  std::uint64_t invalid_inputs = 0;
};

class HeadingKalmanFilter {
 public:
  explicit HeadingKalmanFilter(const HeadingFilterParams& params = {});

  // The host's handover: heading (rad, any range) and its variance (rad^2). The bias
  // estimate is kept; its correlation with the old heading is dropped.
  void seed(double heading_rad, double heading_variance_rad2);
  bool seeded() const { return seeded_; }

  // Eqs. 16-18 with the PDR heading increment (clockwise, rad) over dt_s seconds.
  void predict(double pdr_heading_increment_rad, double dt_s);

  // Eqs. 19-22 with a magnetometer heading (compass, rad). The variance defaults to the
  // parameter's (1.5 deg)^2; pass one to weigh a particular measurement differently.
  UpdateOutcome update(double mag_heading_rad);
  UpdateOutcome update(double mag_heading_rad, double mag_variance_rad2);

  double heading_rad() const { return x_(0); }              // [0, 2pi)
  double heading_variance_rad2() const { return P_(0, 0); }
  double bias_rad_s() const { return x_(1); }               // clockwise-positive
  double bias_variance_rad2_s2() const { return P_(1, 1); }
  const Eigen::Vector2d& state() const { return x_; }
  const Eigen::Matrix2d& covariance() const { return P_; }

  // Last update's innovation (wrapped, rad) and its normalised square nu^2 / S.
  double last_innovation_rad() const { return last_innovation_; }
  double last_nis() const { return last_nis_; }

  const HeadingFilterStatistics& statistics() const { return stats_; }
  const HeadingFilterParams& params() const { return p_; }
  void reset();  // back to unseeded, bias 0 with its prior

 private:
  HeadingFilterParams p_;
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d P_ = Eigen::Matrix2d::Zero();
  bool seeded_ = false;
  std::uint32_t consecutive_rejections_ = 0;
  double last_innovation_ = 0.0;
  double last_nis_ = 0.0;
  HeadingFilterStatistics stats_;
};

}  // namespace pdrnav::magnetometer
