#include "pdrnav/core/error_state_filter.hpp"

#include <Eigen/LU>  // fixed-size inverse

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
  p_(kRollingHeight, kRollingHeight) = params_.rolling_height_sigma_m * params_.rolling_height_sigma_m;
}

void ErrorStateFilter::propagate(const Eigen::Matrix3d& r_nb, const Eigen::Vector3d& f_world, double dt) {
  // Non-zero blocks of F_c: (p,v) = I, (v,phi) = -[f x], (v,ba) = -R, (phi,bg) = -R.
  const Eigen::Matrix3d fvphi = -skew(f_world) * dt;
  const Eigen::Matrix3d fvba = -r_nb * dt;
  const Eigen::Matrix3d& fphibg = fvba;

  // P = F P F^T in place. F P changes only the position, velocity and attitude block rows,
  // each from rows that are still unchanged when it is computed (position from velocity,
  // velocity from attitude and accel bias, attitude from gyro bias): no copy of P is needed.
  p_.middleRows<3>(kPos).noalias() += dt * p_.middleRows<3>(kVel);
  p_.middleRows<3>(kVel).noalias() += fvphi * p_.middleRows<3>(kAtt);
  p_.middleRows<3>(kVel).noalias() += fvba * p_.middleRows<3>(kAccelBias);
  p_.middleRows<3>(kAtt).noalias() += fphibg * p_.middleRows<3>(kGyroBias);
  // (F P) F^T: the same for the block columns, in the same order.
  p_.middleCols<3>(kPos).noalias() += dt * p_.middleCols<3>(kVel);
  p_.middleCols<3>(kVel).noalias() += p_.middleCols<3>(kAtt) * fvphi.transpose();
  p_.middleCols<3>(kVel).noalias() += p_.middleCols<3>(kAccelBias) * fvba.transpose();
  p_.middleCols<3>(kAtt).noalias() += p_.middleCols<3>(kGyroBias) * fphibg.transpose();

  // Q: white accel/gyro noise and bias random walks; isotropic, so R Q R^T = Q.
  const double qv = params_.accel_noise_mps2 * params_.accel_noise_mps2 * dt;
  const double qa = params_.gyro_noise_rad_s * params_.gyro_noise_rad_s * dt;
  const double qba = params_.accel_bias_walk_mps2_sqrt_s * params_.accel_bias_walk_mps2_sqrt_s * dt;
  const double qbg = params_.gyro_bias_walk_rad_s_sqrt_s * params_.gyro_bias_walk_rad_s_sqrt_s * dt;
  const double qh = params_.rolling_height_walk_m_sqrt_s * params_.rolling_height_walk_m_sqrt_s * dt;
  for (int i = 0; i < 3; ++i) {
    p_(kVel + i, kVel + i) += qv;
    p_(kAtt + i, kAtt + i) += qa;
    p_(kAccelBias + i, kAccelBias + i) += qba;
    p_(kGyroBias + i, kGyroBias + i) += qbg;
  }
  p_(kRollingHeight, kRollingHeight) += qh;
}

void ErrorStateFilter::add_attitude_variance(double variance_rad2) {
  for (int i = 0; i < 3; ++i) p_(kAtt + i, kAtt + i) += variance_rad2;
}

void ErrorStateFilter::add_velocity_variance(double variance_m2_s2) {
  for (int i = 0; i < 3; ++i) p_(kVel + i, kVel + i) += variance_m2_s2;
}

void ErrorStateFilter::add_attitude_variance(const Eigen::Vector3d& axis_world, double variance_rad2) {
  p_.block<3, 3>(kAtt, kAtt).noalias() += variance_rad2 * axis_world * axis_world.transpose();
}

template <int M>
ErrorStateFilter::Vector ErrorStateFilter::update(const Eigen::Matrix<double, kStates, M>& pht,
                                                  const Eigen::Matrix<double, M, M>& s,
                                                  const Eigen::Matrix<double, M, 1>& innovation) {
  // Small fixed sizes (M <= 3): the closed-form inverse of the SPD S and coefficient-wise
  // products; Eigen's blocked GEMM and triangular solves cost more than the arithmetic here.
  const Eigen::Matrix<double, M, M> s_inv = s.inverse();
  const Eigen::Matrix<double, kStates, M> k = pht.lazyProduct(s_inv);
  const Vector dx = k.lazyProduct(innovation);
  p_.noalias() -= k.lazyProduct(pht.transpose());
  // Symmetrise (rounding would otherwise let P drift from symmetry over millions of steps).
  for (int j = 0; j < kStates; ++j)
    for (int i = j + 1; i < kStates; ++i) p_(i, j) = p_(j, i) = 0.5 * (p_(i, j) + p_(j, i));
  return dx;
}

ErrorStateFilter::Vector ErrorStateFilter::rolling_contact_update(const Eigen::Vector3d& v_estimated,
                                                                  const Eigen::Vector3d& roll,
                                                                  double rolling_height_m,
                                                                  const Eigen::Vector3d& sigma_mps) {
  // z = 0 - (v - h roll); H = [0 I 0 0 0 -roll]: P H^T is a block column of P less the height
  // column times roll^T, and H P H^T follows from it.
  Eigen::Matrix<double, kStates, 3> pht = p_.middleCols<3>(kVel);
  pht.noalias() -= p_.col(kRollingHeight) * roll.transpose();
  Eigen::Matrix3d s = pht.middleRows<3>(kVel);
  s.noalias() -= roll * pht.row(kRollingHeight);
  s.diagonal() += sigma_mps.cwiseAbs2();
  return update<3>(pht, s, rolling_height_m * roll - v_estimated);
}

ErrorStateFilter::Vector ErrorStateFilter::zero_yaw_rate_update(double mean_yaw_rate_residual,
                                                                const Eigen::Vector3d& up_body, double sigma_rad_s) {
  // z = up_b . mean(w - b) is the vertical part of the bias error: H = [0 .. up_b^T on the
  // gyro bias .. 0].
  const Eigen::Matrix<double, kStates, 1> pht = p_.middleCols<3>(kGyroBias) * up_body;
  Eigen::Matrix<double, 1, 1> s;
  s(0, 0) = up_body.dot(pht.segment<3>(kGyroBias)) + sigma_rad_s * sigma_rad_s;
  Eigen::Matrix<double, 1, 1> z;
  z(0, 0) = mean_yaw_rate_residual;
  return update<1>(pht, s, z);
}

}  // namespace pdrnav
