#pragma once
// Places the instrumented foot's footsteps along a scenario's path: each walking segment is
// divided into a whole number of equal strides (so footsteps land exactly on segment ends,
// the foot of a stair, a corridor corner), and each footstep gets its stance interval, its
// yaw at landing and at lift-off, and the gait of the swing that leaves it. Footsteps are
// scenario-sized (one per stride), not sample-sized, so they are all planned up front.
#include <vector>

#include <Eigen/Core>

#include "pdrnav/sim/scenario.hpp"

namespace pdrnav::sim {

// A stance is ground contact from heel strike (t_land) to toe-off (t_lift): the foot rolls
// about its heel down to flat (heel rocker), stands flat (the only part where the sensor is
// still), then rolls about the ball of the foot up to toe-off (forefoot rocker).
struct Footstep {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  // sensor position while the foot is flat (ENU)
  double t_land = 0.0, t_lift = 0.0;  // heel strike and toe-off
  double contact_s = 0.0;             // the gait's ground contact, before any stop lengthens it
  double heel_rocker_s = 0.0;         // [t_land, t_flat()]: rolling down about the heel
  double forefoot_rocker_s = 0.0;     // [t_heel_off(), t_lift]: rolling up about the ball
  double yaw_land = 0.0, yaw_lift = 0.0;  // ENU yaw, unwrapped; differ by a stance pivot
  double pitch = 0.0;                 // foot flat on the ground (slope), positive toe down
  double land_pitch = 0.0;            // at heel strike (toe up: below pitch)
  double lift_pitch = 0.0;            // at toe-off (toe down: above pitch)
  // The foot is flat and the sensor exactly still in [t_flat(), t_heel_off()].
  double t_flat() const { return t_land + heel_rocker_s; }
  double t_heel_off() const { return t_lift - forefoot_rocker_s; }
  int context = 0;
  double path_m = 0.0;                // horizontal distance along the path
  bool calibration = false;           // landed on a calibration circle
  // The swing leaving this footstep (unused for the last one):
  double clearance_m = 0.0, toe_off_rad = 0.0, heel_strike_rad = 0.0, roll_rad = 0.0;
  int vertical = 0;  // 0 slope: height follows the progress; +1 stairs up (early); -1 down (late)
  bool lift = false; // the swing is a lift in place (no heel-strike burst)
};

class FootstepPlanner {
 public:
  static std::vector<Footstep> plan(const Scenario& scenario);
};

}  // namespace pdrnav::sim
