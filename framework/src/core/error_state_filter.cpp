#include "pdrnav/core/error_state_filter.hpp"

#include <Eigen/Cholesky>

namespace pdrnav {

namespace {
Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}
}  // namespace

ErrorStateFilter::ErrorStateFilter(const FilterParameters& params) : params_(params) {}

void ErrorStateFilter::reset(double tilt_sigma_rad, double heading_sigma_rad, double accel_bias_sigma,
                             double gyro_bias_sigma) {
  p_.setZero();
  // The start point defines the origin and the start velocity is zero: both exactly known.
  p_.diagonal().segment<3>(kVel).setConstant(1e-6);
  p_(kAtt + 0, kAtt + 0) = tilt_sigma_rad * tilt_sigma_rad;
  p_(kAtt + 1, kAtt + 1) = tilt_sigma_rad * tilt_sigma_rad;
  p_(kAtt + 2, kAtt + 2) = heading_sigma_rad * heading_sigma_rad;
  p_.diagonal().segment<3>(kAccelBias).setConstant(accel_bias_sigma * accel_bias_sigma);
  p_.diagonal().segment<3>(kGyroBias).setConstant(gyro_bias_sigma * gyro_bias_sigma);
}

void ErrorStateFilter::propagate(const Eigen::Matrix3d& r_nb, const Eigen::Vector3d& f_world, double dt) {
  // Non-zero blocks of F_c: (p,v) = I, (v,phi) = -[f x], (v,ba) = -R, (phi,bg) = -R.
  const Eigen::Matrix3d fvphi = -skew(f_world) * dt;
  const Eigen::Matrix3d fvba = -r_nb * dt;
  const Eigen::Matrix3d& fphibg = fvba;

  // A = F P, one block row at a time (the bias rows are unchanged).
  Matrix15 a = p_;
  a.middleRows<3>(kPos).noalias() += dt * p_.middleRows<3>(kVel);
  a.middleRows<3>(kVel).noalias() += fvphi * p_.middleRows<3>(kAtt);
  a.middleRows<3>(kVel).noalias() += fvba * p_.middleRows<3>(kAccelBias);
  a.middleRows<3>(kAtt).noalias() += fphibg * p_.middleRows<3>(kGyroBias);

  // P = A F^T, one block column at a time.
  p_ = a;
  p_.middleCols<3>(kPos).noalias() += dt * a.middleCols<3>(kVel);
  p_.middleCols<3>(kVel).noalias() += a.middleCols<3>(kAtt) * fvphi.transpose();
  p_.middleCols<3>(kVel).noalias() += a.middleCols<3>(kAccelBias) * fvba.transpose();
  p_.middleCols<3>(kAtt).noalias() += a.middleCols<3>(kGyroBias) * fphibg.transpose();

  // Q: white accel/gyro noise and bias random walks; isotropic, so R Q R^T = Q.
  const double qv = params_.accel_noise_mps2 * params_.accel_noise_mps2 * dt;
  const double qa = params_.gyro_noise_rad_s * params_.gyro_noise_rad_s * dt;
  const double qba = params_.accel_bias_walk_mps2_sqrt_s * params_.accel_bias_walk_mps2_sqrt_s * dt;
  const double qbg = params_.gyro_bias_walk_rad_s_sqrt_s * params_.gyro_bias_walk_rad_s_sqrt_s * dt;
  for (int i = 0; i < 3; ++i) {
    p_(kVel + i, kVel + i) += qv;
    p_(kAtt + i, kAtt + i) += qa;
    p_(kAccelBias + i, kAccelBias + i) += qba;
    p_(kGyroBias + i, kGyroBias + i) += qbg;
  }
}

void ErrorStateFilter::add_attitude_variance(double variance_rad2) {
  for (int i = 0; i < 3; ++i) p_(kAtt + i, kAtt + i) += variance_rad2;
}

void ErrorStateFilter::add_attitude_variance(const Eigen::Vector3d& axis_world, double variance_rad2) {
  p_.block<3, 3>(kAtt, kAtt).noalias() += variance_rad2 * axis_world * axis_world.transpose();
}

ErrorStateFilter::Vector15 ErrorStateFilter::zero_velocity_update(const Eigen::Vector3d& v_estimated,
                                                                 double velocity_sigma_mps) {
  const double sv = velocity_sigma_mps > 0 ? velocity_sigma_mps : params_.zupt_noise_mps;
  // H selects dv: P H^T is a block column of P and H P H^T a diagonal block.
  const Eigen::Matrix<double, 15, 3> pht = p_.middleCols<3>(kVel);
  Eigen::Matrix3d s = p_.block<3, 3>(kVel, kVel);
  s.diagonal().array() += sv * sv;
  const Eigen::Matrix<double, 3, 15> kt = s.llt().solve(pht.transpose());
  const Vector15 dx = kt.transpose() * (-v_estimated);
  p_.noalias() -= kt.transpose() * pht.transpose();
  p_ = 0.5 * (p_ + p_.transpose()).eval();
  return dx;
}

ErrorStateFilter::Vector15 ErrorStateFilter::zero_velocity_and_rate_update(
    const Eigen::Vector3d& v_estimated, const Eigen::Vector3d& gyro_residual, double velocity_sigma_mps) {
  const double sv = velocity_sigma_mps > 0 ? velocity_sigma_mps : params_.zupt_noise_mps;
  // H = [0 I 0 0 0; 0 0 0 0 I]; z = [-v; w_measured - b_estimated] (the residual rate is the
  // gyro bias error when the foot does not turn).
  Eigen::Matrix<double, 15, 6> pht;
  pht.leftCols<3>() = p_.middleCols<3>(kVel);
  pht.rightCols<3>() = p_.middleCols<3>(kGyroBias);
  Eigen::Matrix<double, 6, 6> s;
  s.topLeftCorner<3, 3>() = p_.block<3, 3>(kVel, kVel);
  s.topRightCorner<3, 3>() = p_.block<3, 3>(kVel, kGyroBias);
  s.bottomLeftCorner<3, 3>() = p_.block<3, 3>(kGyroBias, kVel);
  s.bottomRightCorner<3, 3>() = p_.block<3, 3>(kGyroBias, kGyroBias);
  const double rv = sv * sv;
  const double rw = params_.zaru_noise_rad_s * params_.zaru_noise_rad_s;
  s.diagonal() += (Eigen::Matrix<double, 6, 1>() << rv, rv, rv, rw, rw, rw).finished();
  Eigen::Matrix<double, 6, 1> z;
  z << -v_estimated, gyro_residual;
  const Eigen::Matrix<double, 6, 15> kt = s.llt().solve(pht.transpose());
  const Vector15 dx = kt.transpose() * z;
  p_.noalias() -= kt.transpose() * pht.transpose();
  p_ = 0.5 * (p_ + p_.transpose()).eval();
  return dx;
}

}  // namespace pdrnav
