#include "pdrnav/sim/footstep_planner.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pdrnav::sim {

namespace {

struct Cadence {
  double stride_m, swing_s, stance_s;
};

Cadence cadence(const GaitParameters& g, double speed) {
  // Faster walking lengthens the stride and shortens the cycle (cadence ~ sqrt(speed)).
  const double cycle = g.stride_time_s * std::sqrt(g.reference_speed_mps / speed);
  const double stance = std::clamp(g.stance_fraction * cycle, g.min_stance_s, g.max_stance_s);
  return {speed * cycle, cycle - stance, stance};
}

}  // namespace

std::vector<Footstep> FootstepPlanner::plan(const Scenario& sc) {
  const GaitParameters& g = sc.gait;
  std::vector<Footstep> out;
  Footstep first;
  first.yaw_land = first.yaw_lift = sc.start_heading_rad;
  first.t_land = 0.0;
  first.t_lift = g.start_still_s;  // standing flat from the start: no heel rocker
  first.land_pitch = first.lift_pitch = first.pitch;
  first.context = sc.segments.empty() ? 0 : sc.context_index(sc.segments.front().context);
  out.push_back(first);
  double heading = sc.start_heading_rad;

  for (const Segment& s : sc.segments) {
    Footstep& last = out.back();
    if (s.type == Segment::Type::stop) {
      last.t_lift += s.duration_s;
      continue;
    }
    if (s.type == Segment::Type::lift) {
      // Up and down in place: a swing back to the same spot, no roll, no pitch, no burst.
      last.clearance_m = s.lift_height_m;
      last.toe_off_rad = last.heel_strike_rad = last.roll_rad = 0.0;
      last.forefoot_rocker_s = 0.0;
      last.lift_pitch = last.pitch;
      last.vertical = 0;
      last.lift = true;
      Footstep f = last;
      f.t_land = last.t_lift + s.duration_s;
      f.t_lift = f.t_land + s.rest_s;
      f.heel_rocker_s = 0.0;
      f.contact_s = 0.0;
      f.land_pitch = f.lift_pitch = f.pitch;
      f.yaw_land = f.yaw_lift = last.yaw_lift;
      f.context = sc.context_index(s.context);
      f.lift = false;
      out.push_back(f);
      continue;
    }
    if (s.has_heading) {
      // A corner: turn the shortest way; part of it as a pivot in this stance, the rest in
      // the air during the next swing.
      double d = std::remainder(s.heading_rad - heading, 2.0 * std::numbers::pi);
      last.yaw_lift = last.yaw_land + g.turn_pivot_fraction * d;
      heading += d;
    }
    const bool stairs = s.type == Segment::Type::stairs;
    const double speed = s.speed_mps > 0.0 ? s.speed_mps : (stairs ? 0.6 : g.speed_mps);
    Cadence c = cadence(g, std::min(speed, stairs ? 1.0 : 3.0));
    // Stairs: one stride of the instrumented foot climbs two steps.
    const int n = stairs ? (s.steps + 1) / 2 : std::max(1, static_cast<int>(std::lround(s.length_m / c.stride_m)));
    const double ds = s.length_m / n;
    c.swing_s *= std::sqrt(ds / c.stride_m);  // a shortened stride takes a little less time
    const double pace = std::clamp(std::sqrt(speed / g.reference_speed_mps), 0.6, 1.2);
    const double grade = stairs ? 0.0 : s.climb_m / s.length_m;
    const Eigen::Vector3d p0 = last.p;
    const double h0 = heading;
    const int ctx = sc.context_index(s.context);
    for (int i = 1; i <= n; ++i) {
      Footstep& from = out.back();
      from.clearance_m = g.clearance_m + (stairs ? 0.05 : 0.0);
      from.toe_off_rad = (stairs ? 0.4 : pace) * g.toe_off_pitch_rad;
      from.heel_strike_rad = (stairs ? 0.2 : pace) * g.heel_strike_pitch_rad;
      from.roll_rad = g.roll_rad;
      // Both rockers scale with the footstep's own ground contact (the first footstep, a
      // standing start, takes the coming segment's); a stop lengthens only the foot-flat.
      const double contact = from.contact_s > 0.0 ? from.contact_s : c.stance_s;
      from.forefoot_rocker_s = std::min(g.forefoot_rocker_fraction * contact, from.t_lift - from.t_flat());
      from.lift_pitch = from.pitch + (from.forefoot_rocker_s > 0.0 ? from.toe_off_rad : 0.0);
      from.vertical = stairs ? (s.climb_m > 0 ? 1 : -1) : 0;
      const double sd = ds * i;
      Footstep f;
      if (s.type == Segment::Type::arc) {
        const double k = s.curvature;
        heading = h0 + k * sd;
        f.p = p0 + Eigen::Vector3d((std::sin(heading) - std::sin(h0)) / k, (std::cos(h0) - std::cos(heading)) / k, 0.0);
      } else {
        f.p = p0 + sd * Eigen::Vector3d(std::cos(h0), std::sin(h0), 0.0);
      }
      f.p.z() = p0.z() + s.climb_m * sd / s.length_m;
      f.yaw_land = f.yaw_lift = heading;
      f.pitch = -std::atan(grade);  // uphill: toe up
      f.context = ctx;
      f.calibration = s.calibration;
      f.path_m = from.path_m + ds;
      f.t_land = from.t_lift + c.swing_s;
      f.t_lift = f.t_land + c.stance_s;
      f.contact_s = c.stance_s;
      f.heel_rocker_s = g.heel_rocker_fraction * c.stance_s;
      f.land_pitch = f.pitch - (f.heel_rocker_s > 0.0 ? from.heel_strike_rad : 0.0);
      f.lift_pitch = f.pitch;
      out.push_back(f);
    }
  }
  out.back().t_lift += g.end_still_s;  // standing flat to the end: no forefoot rocker
  return out;
}

}  // namespace pdrnav::sim
