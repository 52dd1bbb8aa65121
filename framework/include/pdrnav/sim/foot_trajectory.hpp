#pragma once
// The instrumented foot's motion as an analytic function of time, with its first and second
// derivatives in closed form, so the ideal IMU derived from it is exact (no numerical
// differentiation). The foot is rigid and rolls without slipping over a circular roll-over
// shape (GaitParameters::rollover_radius_m) with the sensor sensor_height_m above the
// contact, so the sensor moves for most of every stance, as a point on a wheel does:
//   heel rocker:     from heel strike (already rolling down) to foot-flat;
//   foot flat:       at the slope's pitch, the sensor still but for a small wobble of the
//                    foot on the floor and, over a rest, a slow creep (exactly still without);
//   forefoot rocker: from heel-off (at rest) to toe-off (still rolling), turning the
//                    stance's share of a corner on the ball of the foot;
//   swing:           position and pitch by quintics that join the rockers' position, velocity
//                    and acceleration (pitch, rate and angular acceleration) at both ends,
//                    plus the stairs' early/late rise, a clearance bump, yaw by a septic
//                    smoothstep, a small roll, and a heel-strike burst (a windowed sinusoid of
//                    a few g) just before heel strike.
// Attitude is R = Rz(yaw) Ry(pitch) Rx(roll); every profile is at least C2, so the body rate
// is C1 and the specific force C0.
#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pdrnav/sim/footstep_planner.hpp"

namespace pdrnav::sim {

struct FootState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  // sensor position, ENU
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Matrix3d r_nb = Eigen::Matrix3d::Identity();  // body FLU -> world ENU
  Eigen::Vector3d omega_b = Eigen::Vector3d::Zero();   // body angular rate
  double yaw = 0.0;  // ENU yaw of body x (unwrapped)
  bool stance = true;    // the foot flat (the sensor still but for the stance wobble)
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
  // The sensor while footstep f rolls from heel strike to flat (heel) or from heel-off to toe-off.
  FootState rocker(const Footstep& f, double t, bool heel) const;
  // The sensor while footstep k is flat: still, but for the stance wobble and the rest creep.
  FootState flat(std::size_t k, double t) const;

  std::vector<Footstep> steps_;
  GaitParameters gait_;
  std::size_t k_ = 0;
};

}  // namespace pdrnav::sim
