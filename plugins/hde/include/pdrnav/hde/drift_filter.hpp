#pragma once
// The Kalman filter behind heuristic drift elimination. Where Borenstein's HDE/HDR feed a
// binary integral controller (a fixed +-i_c per stride on the z-gyro correction), this keeps
// the same two quantities as states with covariances, so that every snap is weighed against
// how well the heading is already known (the gate Jimenez et al. found necessary):
//   c      the total correction added (clockwise) to the PDR heading, rad;
//   d      the residual virtual z-gyro drift it compensates: dc/dt, rad/s;
//   theta  the direction of the current straight leg in the corrected frame, rad; a
//          per-leg nuisance state (a dominant direction with the walker's path scatter, or the
//          unknown direction of a tunnel stretch), reset at every leg;
//   b      the offset of a disturbed magnetometer's heading from the true one, rad: a
//          nuisance state for a relative magnetic measurement (straight-path mode), unused
//          (zero, with zero variance) until start_offset.
// A stride walked at PDR-frame direction psi, age seconds ago, measures
//   psi = theta - c(t_now - age) = theta - c + d * age,   H = [-1, age, 1, 0];
// a magnetic heading m at a footfall of PDR heading psi_now measures
//   m - psi_now = c + b,                                  H = [1, 0, 0, 1].
#include <Eigen/Core>

namespace pdrnav::hde {

struct DriftFilterParams {
  double drift_prior_sigma_rad_s = 0.0;  // 1 sigma of d at the start
  double drift_walk_rad_s_sqrt_s = 0.0;  // random walk of d
};

class DriftFilter {
 public:
  explicit DriftFilter(const DriftFilterParams& p = {});

  // The host's correction and its variance (shadow mode, seed): c and P_cc are replaced, d
  // and b and their variances kept (the PDR's residual drift, whoever steers; the local
  // disturbance), correlations dropped. theta is invalidated.
  void follow(double correction_rad, double variance_rad2);
  // The steering aid's drift rate and its variance (shadow mode, when it says them): d and
  // P_dd replaced, d's correlations dropped.
  void follow_drift(double drift_rad_s, double variance);

  // Over dt: c += d dt; heading_noise_rad2 is the white heading noise gained in dt (the PDR's
  // variance growth and the turn term), the drift random walk integrates into c.
  // offset_noise_rad2 is the random walk of b over the step (the disturbance changes along
  // the path).
  void predict(double dt_s, double heading_noise_rad2, double offset_noise_rad2 = 0.0);
  // The PDR moved its own heading by -dc (a rest correction): keep the fused heading.
  void shift_correction(double dc_rad);
  // The PDR changed its own drift (its gyro bias estimate): the residual changes with it.
  void shift_drift(double dd_rad_s);

  // A leg along a known direction (a dominant direction), with the walker's path scatter.
  void start_leg(double theta_rad, double variance_rad2);
  // A leg of unknown direction, started by its first stride (PDR-frame direction psi, noise
  // variance r, age s): theta = psi + c - d age, correlated with c and d accordingly.
  void start_leg_from_stride(double psi_rad, double r_rad2, double age_s);
  bool has_leg() const { return has_leg_; }
  void end_leg() { has_leg_ = false; }

  // A stride's PDR-frame direction psi (age s ago), noise variance r. Innovation (wrapped),
  // its variance, and the update itself (Joseph form).
  double innovation(double psi_rad, double age_s) const;
  double innovation_variance(double r_rad2, double age_s) const;
  void update(double psi_rad, double r_rad2, double age_s);

  // The magnetometer offset: started by a first magnetic heading m - psi_now = z (noise
  // variance r): b = z - c, correlated with c accordingly; then measured with every one.
  void start_offset(double z_rad, double r_rad2);
  void forget_offset();
  bool has_offset() const { return offset_started_; }
  double offset_innovation(double z_rad) const;
  double offset_innovation_variance(double r_rad2) const;
  void observe_offset(double z_rad, double r_rad2);
  double offset_rad() const { return x_(3); }
  double offset_variance() const { return P_(3, 3); }

  // The correction as it was age seconds ago, and its variance (for leg means).
  double correction_at(double age_s) const { return x_(0) - x_(1) * age_s; }
  double correction_variance_at(double age_s) const {
    return P_(0, 0) - 2.0 * age_s * P_(0, 1) + age_s * age_s * P_(1, 1);
  }
  // A direct measurement of d (variance r): after a rest, the PDR's own bias estimate.
  void observe_drift(double d_rad_s, double r);
  // Admit more heading uncertainty (resuming after the building looked non-rectilinear).
  void inflate_correction_variance(double add_rad2);

  double correction_rad() const { return x_(0); }  // (-pi, pi]
  double correction_variance_rad2() const { return P_(0, 0); }
  double drift_rad_s() const { return x_(1); }
  double drift_variance() const { return P_(1, 1); }
  double theta_rad() const { return x_(2); }
  const Eigen::Matrix4d& covariance() const { return P_; }

 private:
  // One scalar measurement: row H, innovation nu, noise variance r.
  void apply(const Eigen::RowVector4d& H, double nu, double r);
  void wrap_angles();
  DriftFilterParams p_;
  Eigen::Vector4d x_ = Eigen::Vector4d::Zero();
  Eigen::Matrix4d P_ = Eigen::Matrix4d::Zero();
  bool has_leg_ = false;
  bool offset_started_ = false;
};

}  // namespace pdrnav::hde
