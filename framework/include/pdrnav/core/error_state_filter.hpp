#pragma once
// 16-state error-state EKF of the ZUPT-aided INS:
//   [dp, dv, phi, d_accel_bias, d_gyro_bias, d_rolling_height],
// phi the attitude error in the world frame (true R = exp(phi) * estimated R).
// Continuous error dynamics (Foxlin 2005, Skog et al. 2010):
//   dp' = dv,  dv' = -[f_n x] phi - R d_ba,  phi' = -R d_bg,  biases and height: random walks.
// The transition F = I + F_c dt is block-sparse; propagate() multiplies only the non-zero
// blocks, which is what makes the core run at millions of samples per second.
//
// The stance measurement is the rolling-contact update (docs/accuracy.md, "Strides"): a
// foot on the ground rolls over its sole, like a wheel on the floor, so the sensor sitting h
// above the contact moves at v = w x (h up) = h (w_y, -w_x, 0) (world frame), not at zero.
// A plain ZUPT that forces v = 0 on a rolling foot erases that motion and shortens every
// stride (2-3 % on real walks). h is the "rolling height" state: it depends on the mount and
// the shoe, so the filter estimates it from the stances themselves (the accelerometers see
// the rolling motion the gyros predict).
#include <Eigen/Core>

#include "pdrnav/core/pdr_parameters.hpp"

namespace pdrnav {

class ErrorStateFilter {
 public:
  static constexpr int kStates = 16;
  using Matrix = Eigen::Matrix<double, kStates, kStates>;
  using Vector = Eigen::Matrix<double, kStates, 1>;
  static constexpr int kPos = 0, kVel = 3, kAtt = 6, kAccelBias = 9, kGyroBias = 12, kRollingHeight = 15;

  explicit ErrorStateFilter(const FilterParameters& params = {});

  // Covariance at the end of the initial alignment (the rolling height's from the parameters).
  void reset(double tilt_sigma_rad, double heading_sigma_rad, double accel_bias_sigma,
             double gyro_bias_sigma);
  // P <- F P F^T + Q over one interval of dt with world specific force f_n and attitude R.
  void propagate(const Eigen::Matrix3d& r_nb, const Eigen::Vector3d& f_world, double dt);
  // Adds variance to the three attitude error states (unmodelled rotation, e.g. gyro clipping).
  void add_attitude_variance(double variance_rad2);
  // Adds variance to the three velocity error states (motion given back to the INS).
  void add_velocity_variance(double variance_m2_s2);
  // Adds variance along one world axis (unit vector) of the attitude error.
  void add_attitude_variance(const Eigen::Vector3d& axis_world, double variance_rad2);

  // Rolling-contact update: the contact point is still, v - h * roll = 0, with roll =
  // (w_y, -w_x, 0) from the world-frame angular rate, h the current rolling-height estimate
  // and sigma the 1-sigma of the velocity residual (per axis). roll = 0 is a plain ZUPT.
  // Returns the error-state correction.
  Vector rolling_contact_update(const Eigen::Vector3d& v_estimated, const Eigen::Vector3d& roll,
                                double rolling_height_m, const Eigen::Vector3d& sigma_mps);
  // Zero yaw-rate update over a block of a rest: the block's mean bias-corrected rate about
  // the vertical, z = mean(up_b . (w - b_estimated)), is that part of the gyro bias error
  // (up_body: the world's up in body axes), with sigma its 1-sigma.
  Vector zero_yaw_rate_update(double mean_yaw_rate_residual, const Eigen::Vector3d& up_body, double sigma_rad_s);

  const Matrix& covariance() const { return p_; }

 private:
  template <int M>
  Vector update(const Eigen::Matrix<double, kStates, M>& pht, const Eigen::Matrix<double, M, M>& s,
                const Eigen::Matrix<double, M, 1>& innovation);

  FilterParameters params_;
  Matrix p_ = Matrix::Zero();
};

}  // namespace pdrnav
