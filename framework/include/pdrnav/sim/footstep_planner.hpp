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

struct Footstep {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  // sensor position during the stance (ENU)
  double t_land = 0.0, t_lift = 0.0;  // the stance: velocity exactly zero in [t_land, t_lift]
  double yaw_land = 0.0, yaw_lift = 0.0;  // ENU yaw, unwrapped; differ by a stance pivot
  double pitch = 0.0;                 // foot flat on the ground (slope), positive toe down
  int context = 0;
  double path_m = 0.0;                // horizontal distance along the path
  bool calibration = false;           // landed on a calibration circle
  // The swing leaving this footstep (unused for the last one):
  double clearance_m = 0.0, toe_off_rad = 0.0, heel_strike_rad = 0.0, roll_rad = 0.0;
  int vertical = 0;  // 0 slope: height follows the progress; +1 stairs up (early); -1 down (late)
};

class FootstepPlanner {
 public:
  static std::vector<Footstep> plan(const Scenario& scenario);
};

}  // namespace pdrnav::sim
