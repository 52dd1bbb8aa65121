#pragma once
// Strapdown mechanization in the local ENU frame (flat, non-rotating earth: walks are short
// and slow, and consumer gyros cannot see the earth rate). Attitude integrates with the
// exact exponential of the coning-corrected rotation vector, so 600 deg/s at 60 Hz (10 deg
// per sample) costs no accuracy; specific force is rotated at both ends of the interval
// (trapezoid in the navigation frame), which carries the sculling term to second order.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace pdrnav {

struct NavState {
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();  // body FLU -> world ENU
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

// Rotation vector -> unit quaternion, exact for any angle.
Eigen::Quaterniond quaternion_from_rotation_vector(const Eigen::Vector3d& theta);

class Strapdown {
 public:
  explicit Strapdown(double gravity_mps2 = 9.80665);

  void reset(const NavState& state);
  // Integrates one interval from the previous (bias-corrected) sample to this one.
  void integrate(const Eigen::Vector3d& gyro_prev, const Eigen::Vector3d& gyro,
                 const Eigen::Vector3d& accel_prev, const Eigen::Vector3d& accel, double dt);
  // Applies an estimated error (attitude error phi in the world frame: R <- exp(phi) R).
  void correct(const Eigen::Vector3d& dp, const Eigen::Vector3d& dv, const Eigen::Vector3d& phi);

  const NavState& state() const { return state_; }
  const Eigen::Matrix3d& rotation() const { return r_nb_; }
  // Specific force of the last interval in the world frame (for the error dynamics).
  const Eigen::Vector3d& specific_force_world() const { return f_world_; }
  double gravity() const { return gravity_; }

 private:
  double gravity_;
  NavState state_;
  Eigen::Matrix3d r_nb_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d f_world_ = Eigen::Vector3d::Zero();
};

}  // namespace pdrnav
