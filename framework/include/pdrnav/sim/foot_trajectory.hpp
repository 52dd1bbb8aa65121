#pragma once
// The instrumented foot's motion as an analytic function of time, with its first and second
// derivatives in closed form, so the ideal IMU derived from it is exact (no numerical
// differentiation). Between footsteps:
//   stance: position fixed (velocity exactly zero), foot flat at the slope's pitch, yaw
//           pivoting smoothly from its landing to its lift-off value (a turn on the spot);
//   swing:  horizontal progress along the chord and yaw by a septic smoothstep (zero speed,
//           acceleration and jerk at both ends), height by the same profile (early for
//           stairs up, late for stairs down) plus a clearance bump, pitch toe-down at
//           toe-off and toe-up at heel strike, a small roll, and a heel-strike burst (a
//           windowed sinusoid of a few g) just before foot-flat.
// Attitude is R = Rz(yaw) Ry(pitch) Rx(roll); every profile is at least C2, so the body rate
// is C1 and the specific force C0.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "pdrnav/sim/footstep_planner.hpp"

namespace pdrnav::sim {

struct FootState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  // sensor position, ENU
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Matrix3d r_nb = Eigen::Matrix3d::Identity();  // body FLU -> world ENU
  Eigen::Vector3d omega_b = Eigen::Vector3d::Zero();   // body angular rate
  double yaw = 0.0;  // ENU yaw of body x (unwrapped)
  bool stance = true;
  int context = 0;
  std::size_t footstep = 0;  // the footstep of this stance, or the one the swing left
};

class FootTrajectory {
 public:
  FootTrajectory(std::vector<Footstep> steps, const GaitParameters& gait);
  double duration() const { return steps_.back().t_lift; }
  const std::vector<Footstep>& footsteps() const { return steps_; }
  // Fastest for non-decreasing t (a cursor); any t in [0, duration] works.
  FootState evaluate(double t);

 private:
  std::vector<Footstep> steps_;
  GaitParameters gait_;
  std::size_t k_ = 0;
};

}  // namespace pdrnav::sim
