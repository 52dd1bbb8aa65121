// The simulator's foot kinematics: analytic derivatives agree with finite differences, and
// the ideal IMU integrated by pdrnav's own Strapdown (with ideal zero-velocity resets during
// the true stances) reproduces the true track.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "pdrnav/core/strapdown.hpp"
#include "pdrnav/sim/foot_trajectory.hpp"
#include "pdrnav/sim/footstep_planner.hpp"
#include "pdrnav/sim/scenario.hpp"

using namespace pdrnav;
using namespace pdrnav::sim;

namespace {

// ~420 m: calibration circle, corners, arcs, a winding trail with climb, stairs up and
// down, stops and pace changes.
const char* kWalk = R"(
name: consistency
start_heading_deg: 30
gait: {start_still_s: 2, end_still_s: 1, stance_wobble_deg_s: 0, rest_creep_tilt_deg: 0}  # ideal ZUPTs need a still foot-flat
segments:
  - {type: circle, radius_m: 3, turns: 1, direction: left}
  - {type: straight, length_m: 40, heading_deg: 75, climb_m: 3}
  - {type: arc, radius_m: 15, angle_deg: 120, speed_mps: 1.8}
  - {type: stop, duration_s: 3}
  - {type: waypoints, frame_heading_deg: 25, points_m: [[0, 20], [15, 20], [15, 0, -1], [30, 0]], context: indoor}
  - {type: stairs, steps: 16, direction: up, heading_deg: 115}
  - {type: straight, length_m: 4}
  - {type: stairs, steps: 16, direction: down, heading_deg: 295}
  - {type: trail, length_m: 220, climb_m: -12, seed: 5, speed_mps: 0.9, context: outdoor}
  - {type: arc, radius_m: 6, angle_deg: -200, speed_mps: 1.2}
)";

Eigen::Vector3d ideal_accel(const FootState& s) {
  return s.r_nb.transpose() * (s.a + Eigen::Vector3d(0.0, 0.0, 9.80665));
}

}  // namespace

TEST(SimKinematics, AnalyticDerivativesMatchFiniteDifferences) {
  const Scenario sc = Scenario::parse(kWalk, "walk.yaml");
  FootTrajectory traj(FootstepPlanner::plan(sc), sc.gait);
  const double h = 1e-5;
  double worst_v = 0, worst_a = 0, worst_w = 0;
  for (double t = 0.0; t < traj.duration() - 2 * h; t += 0.0037) {
    const FootState s0 = traj.evaluate(t - h), s1 = traj.evaluate(t), s2 = traj.evaluate(t + h);
    worst_v = std::max(worst_v, ((s2.p - s0.p) / (2 * h) - s1.v).norm());
    worst_a = std::max(worst_a, ((s2.v - s0.v) / (2 * h) - s1.a).norm());
    // R' = R [w x]
    const Eigen::Matrix3d dr = s1.r_nb.transpose() * (s2.r_nb - s0.r_nb) / (2 * h);
    const Eigen::Vector3d w(dr(2, 1), dr(0, 2), dr(1, 0));
    worst_w = std::max(worst_w, (w - s1.omega_b).norm());
  }
  std::printf("finite differences: v %.2e m/s, a %.2e m/s^2, w %.2e rad/s\n", worst_v, worst_a, worst_w);
  EXPECT_LT(worst_v, 1e-4);
  EXPECT_LT(worst_a, 2e-2);  // the heel-strike burst has |a'''| ~ 1e5 m/s^4
  EXPECT_LT(worst_w, 1e-4);
}

// The default gait: the foot rolls over its sole (heel rocker, a slow mid-stance roll with
// wobble about the floor contact and, in the rests, a slow creep about all three axes,
// forefoot rocker), so the sensor is never exactly still.
// Its derivatives must still agree, and during the truth's stance (foot flat) it moves only
// as a foot on the floor does: centimetres per second, not the swing's metres.
TEST(SimKinematics, RollingFootIsConsistentAndSlowWhileFlat) {
  std::string walk = kWalk;
  const std::string still = ", stance_wobble_deg_s: 0, rest_creep_tilt_deg: 0";
  walk.replace(walk.find(still), still.size(), ", rest_creep_turn_deg: 0.25");  // every motion of a flat foot
  const Scenario sc = Scenario::parse(walk, "walk.yaml");
  FootTrajectory traj(FootstepPlanner::plan(sc), sc.gait);
  const double h = 1e-5;
  double worst_v = 0, worst_a = 0, worst_w = 0, flat_speed = 0, swing_speed = 0, flat_rate = 0;
  for (double t = 0.0; t < traj.duration() - 2 * h; t += 0.0037) {
    const FootState s0 = traj.evaluate(t - h), s1 = traj.evaluate(t), s2 = traj.evaluate(t + h);
    worst_v = std::max(worst_v, ((s2.p - s0.p) / (2 * h) - s1.v).norm());
    worst_a = std::max(worst_a, ((s2.v - s0.v) / (2 * h) - s1.a).norm());
    const Eigen::Matrix3d dr = s1.r_nb.transpose() * (s2.r_nb - s0.r_nb) / (2 * h);
    worst_w = std::max(worst_w, (Eigen::Vector3d(dr(2, 1), dr(0, 2), dr(1, 0)) - s1.omega_b).norm());
    if (s1.stance) {
      flat_speed = std::max(flat_speed, s1.v.norm());
      flat_rate = std::max(flat_rate, s1.omega_b.norm());
    } else {
      swing_speed = std::max(swing_speed, s1.v.norm());
    }
  }
  std::printf("rolling foot: finite differences v %.2e m/s, a %.2e m/s^2, w %.2e rad/s; flat foot up to %.3f m/s, "
              "%.2f rad/s; swing up to %.2f m/s\n", worst_v, worst_a, worst_w, flat_speed, flat_rate, swing_speed);
  EXPECT_LT(worst_v, 1e-4);
  EXPECT_LT(worst_a, 2e-2);
  EXPECT_LT(worst_w, 1e-4);
  EXPECT_GT(flat_rate, 0.05);   // the foot rolls and wobbles: never still to a gyro
  EXPECT_LT(flat_speed, 0.08);  // but its sensor moves only as a rolling foot does
  EXPECT_GT(swing_speed, 2.0);
}

TEST(SimKinematics, StrapdownWithIdealZuptReproducesTruth) {
  const Scenario sc = Scenario::parse(kWalk, "walk.yaml");
  FootTrajectory traj(FootstepPlanner::plan(sc), sc.gait);
  const double rate = 1000.0, dt = 1.0 / rate;
  FootState s = traj.evaluate(0.0);
  Strapdown sd;
  NavState init;
  init.q_nb = Eigen::Quaterniond(s.r_nb);
  init.p = s.p;
  sd.reset(init);
  Eigen::Vector3d g_prev = s.omega_b, f_prev = ideal_accel(s), p_prev = s.p;
  double distance = 0.0, worst = 0.0;
  std::size_t stances = 0;
  bool was_stance = true;
  const auto n = static_cast<long>(traj.duration() * rate);
  for (long i = 1; i <= n; ++i) {
    s = traj.evaluate(i * dt);
    const Eigen::Vector3d f = ideal_accel(s);
    sd.integrate(g_prev, s.omega_b, f_prev, f, dt);
    if (s.stance) {
      sd.correct(Eigen::Vector3d::Zero(), -sd.state().v, Eigen::Vector3d::Zero());  // ideal ZUPT
      if (!was_stance) {
        ++stances;
        worst = std::max(worst, (sd.state().p - s.p).norm());
      }
    }
    was_stance = s.stance;
    distance += (s.p - p_prev).norm();
    p_prev = s.p;
    g_prev = s.omega_b;
    f_prev = f;
  }
  const double final_err = (sd.state().p - s.p).norm();
  const double pct = 100.0 * std::max(worst, final_err) / distance;
  std::printf("consistency: %.1f m, %zu stances, worst %.4f m, final %.4f m = %.4f %% of distance\n", distance,
              stances, worst, final_err, pct);
  EXPECT_GT(distance, 300.0);
  EXPECT_GT(stances, 200u);
  EXPECT_LT(pct, 0.05);
}

// The rest creep (GaitParameters::rest_creep_tilt_rad, rest_creep_turn_rad): a standing start begins displaced and
// settles by heel-off, as the real walks' start rests do (0.07-1 deg of tilt in 1.4-2.9 s);
// a stop wanders and comes back; a walking stance's foot-flat stays as it was.
TEST(SimKinematics, ARestingFootCreepsAndAWalkingOneDoesNot) {
  const Scenario sc = Scenario::parse(R"(
name: creep
gait: {start_still_s: 2, end_still_s: 1, stance_wobble_deg_s: 0, rest_creep_turn_deg: 0.25}
segments:
  - {type: straight, length_m: 10, heading_deg: 0}
  - {type: stop, duration_s: 6}
  - {type: straight, length_m: 5}
)",
                                      "creep.yaml");
  FootTrajectory traj(FootstepPlanner::plan(sc), sc.gait);
  const auto& steps = traj.footsteps();
  const auto off_nominal_deg = [&](std::size_t k, double t) {
    const Footstep& f = steps[k];
    const Eigen::Matrix3d nominal =
        Eigen::AngleAxisd(f.yaw_land, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
        Eigen::AngleAxisd(f.pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
    return Eigen::AngleAxisd(nominal.transpose() * traj.evaluate(t).r_nb).angle() * 180.0 / std::numbers::pi;
  };
  const double start = off_nominal_deg(0, 0.0);
  std::printf("standing start: %.3f deg off its flat attitude at t = 0, %.2e at heel-off\n", start,
              off_nominal_deg(0, steps[0].t_heel_off()));
  EXPECT_GT(start, 0.05);
  EXPECT_LT(start, 0.45);  // 0.25 deg peak about each axis
  EXPECT_LT(off_nominal_deg(0, steps[0].t_heel_off()), 1e-6);
  double stop_peak = 0.0, walking_peak = 0.0;
  for (std::size_t k = 1; k + 1 < steps.size(); ++k) {
    const Footstep& f = steps[k];
    double peak = 0.0;
    for (double t = f.t_flat(); t <= f.t_heel_off(); t += 0.01) peak = std::max(peak, off_nominal_deg(k, t));
    double& kind = f.t_heel_off() - f.t_flat() > 3.0 ? stop_peak : walking_peak;
    kind = std::max(kind, peak);
    EXPECT_LT(off_nominal_deg(k, f.t_flat()), 1e-6) << k;
  }
  std::printf("creep: up to %.3f deg in the stop, %.2e deg in a walking foot-flat\n", stop_peak, walking_peak);
  EXPECT_GT(stop_peak, 0.1);
  EXPECT_LT(walking_peak, 0.01);
}
