#pragma once
// 15-state error-state EKF of the ZUPT-aided INS: [dp, dv, phi, d_accel_bias, d_gyro_bias],
// phi the attitude error in the world frame (true R = exp(phi) * estimated R).
// Continuous error dynamics (Foxlin 2005, Skog et al. 2010):
//   dp' = dv,  dv' = -[f_n x] phi - R d_ba,  phi' = -R d_bg,  biases: random walks.
// The transition F = I + F_c dt is block-sparse; propagate() multiplies only the non-zero
// blocks, which is what makes the core run at millions of samples per second.
#include <Eigen/Core>

#include "pdrnav/core/pdr_parameters.hpp"

namespace pdrnav {

class ErrorStateFilter {
 public:
  using Matrix15 = Eigen::Matrix<double, 15, 15>;
  using Vector15 = Eigen::Matrix<double, 15, 1>;
  static constexpr int kPos = 0, kVel = 3, kAtt = 6, kAccelBias = 9, kGyroBias = 12;

  explicit ErrorStateFilter(const FilterParameters& params = {});

  // Covariance at the end of the initial alignment.
  void reset(double tilt_sigma_rad, double heading_sigma_rad, double accel_bias_sigma,
             double gyro_bias_sigma);
  // P <- F P F^T + Q over one interval of dt with world specific force f_n and attitude R.
  void propagate(const Eigen::Matrix3d& r_nb, const Eigen::Vector3d& f_world, double dt);
  // Adds variance to the three attitude error states (unmodelled rotation, e.g. gyro clipping).
  void add_attitude_variance(double variance_rad2);
  // Adds variance along one world axis (unit vector) of the attitude error.
  void add_attitude_variance(const Eigen::Vector3d& axis_world, double variance_rad2);
  // Zero-velocity update: z = 0 - v_estimated. Returns the error-state correction.
  // velocity_sigma_mps <= 0 uses the configured zupt_noise_mps.
  Vector15 zero_velocity_update(const Eigen::Vector3d& v_estimated, double velocity_sigma_mps = 0.0);
  // Zero-velocity plus zero-angular-rate update: the gyro reads its own bias while still.
  Vector15 zero_velocity_and_rate_update(const Eigen::Vector3d& v_estimated,
                                         const Eigen::Vector3d& gyro_residual,
                                         double velocity_sigma_mps = 0.0);

  const Matrix15& covariance() const { return p_; }

 private:
  FilterParameters params_;
  Matrix15 p_ = Matrix15::Zero();
};

}  // namespace pdrnav
