#include "pdrnav/core/strapdown.hpp"

#include <cmath>

namespace pdrnav {

Eigen::Quaterniond quaternion_from_rotation_vector(const Eigen::Vector3d& theta) {
  const double a2 = theta.squaredNorm();
  double s, c;
  if (a2 < 1e-12) {
    // Taylor terms keep the small-angle case exact to double precision.
    s = 0.5 - a2 / 48.0;
    c = 1.0 - a2 / 8.0;
  } else {
    const double a = std::sqrt(a2);
    s = std::sin(0.5 * a) / a;
    c = std::cos(0.5 * a);
  }
  return Eigen::Quaterniond(c, s * theta.x(), s * theta.y(), s * theta.z());
}

Strapdown::Strapdown(double gravity_mps2) : gravity_(gravity_mps2) {}

void Strapdown::reset(const NavState& state) {
  state_ = state;
  state_.q_nb.normalize();
  r_nb_ = state_.q_nb.toRotationMatrix();
}

void Strapdown::integrate(const Eigen::Vector3d& gyro_prev, const Eigen::Vector3d& gyro,
                          const Eigen::Vector3d& accel_prev, const Eigen::Vector3d& accel, double dt) {
  // Rotation vector over the interval for a rate that varies linearly between the samples,
  // with the two-sample coning correction (Savage): theta = w_mid dt + (w0 x w1) dt^2 / 12.
  const Eigen::Vector3d theta = 0.5 * (gyro_prev + gyro) * dt + gyro_prev.cross(gyro) * (dt * dt / 12.0);
  const Eigen::Matrix3d r_prev = r_nb_;
  state_.q_nb = state_.q_nb * quaternion_from_rotation_vector(theta);
  state_.q_nb.normalize();
  r_nb_ = state_.q_nb.toRotationMatrix();

  f_world_ = 0.5 * (r_prev * accel_prev + r_nb_ * accel);
  Eigen::Vector3d a = f_world_;
  a.z() -= gravity_;
  const Eigen::Vector3d v_prev = state_.v;
  state_.v += a * dt;
  state_.p += 0.5 * (v_prev + state_.v) * dt;
}

void Strapdown::correct(const Eigen::Vector3d& dp, const Eigen::Vector3d& dv, const Eigen::Vector3d& phi) {
  state_.p += dp;
  state_.v += dv;
  state_.q_nb = quaternion_from_rotation_vector(phi) * state_.q_nb;
  state_.q_nb.normalize();
  r_nb_ = state_.q_nb.toRotationMatrix();
}

}  // namespace pdrnav
