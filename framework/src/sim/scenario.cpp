#include "pdrnav/sim/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pdrnav/common/error.hpp"
#include "pdrnav/config/config_node.hpp"
#include "pdrnav/config/site_config.hpp"
#include "pdrnav/geo/igrf_model.hpp"
#include "pdrnav/sim/random_source.hpp"

namespace pdrnav::sim {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kG = 9.80665;

double yaw_from_compass_deg(double heading_deg) { return (90.0 - heading_deg) * kDeg; }

// Memsense nIMU (paper Table 1) for the gyro; typical MEMS figures for the accelerometer,
// whose noise and bias the paper does not give.
TriadErrors nimu_gyro() {
  TriadErrors e;
  e.noise_density = 4.2 * kDeg / 60.0;  // ARW 4.2 deg/sqrt(h) = 0.07 deg/sqrt(s)
  e.bias_turn_on_sigma = 80.0 * kDeg / 3600.0;
  e.bias_instability_sigma = 80.0 * kDeg / 3600.0;  // "bias drift 80 deg/h"
  e.bias_correlation_s = 600.0;
  e.scale_factor_sigma = 3000e-6;
  e.misalignment_sigma = 0.1 * kDeg;
  e.range = 1200.0 * kDeg;
  e.lsb = 2400.0 / 65536.0 * kDeg;  // 16 bits over the full range
  return e;
}

TriadErrors mems_accel() {
  TriadErrors e;
  e.noise_density = 150e-6 * kG;  // 150 ug/sqrt(Hz)
  e.bias_turn_on_sigma = 5e-3 * kG;
  e.bias_instability_sigma = 0.2e-3 * kG;
  e.bias_correlation_s = 300.0;
  e.scale_factor_sigma = 3000e-6;
  e.misalignment_sigma = 0.1 * kDeg;
  e.range = 10.0 * kG;
  e.lsb = 20.0 / 65536.0 * kG;
  return e;
}

Eigen::Vector3d vector3(const ConfigNode& n, const std::string& key) {
  const auto v = n.numbers(key, 3);
  return {v[0], v[1], v[2]};
}

// A list of [x, y] or [x, y, z] points (metres).
std::vector<Eigen::Vector3d> points(const ConfigNode& n, const std::string& key) {
  const ConfigNode list = n.child(key);
  if (!list.is_sequence()) list.fail("", "expected a list of [x, y] or [x, y, z] points");
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ConfigNode p = list.element(i);
    if (!p.is_sequence() || (p.size() != 2 && p.size() != 3)) p.fail("", "expected [x, y] or [x, y, z]");
    out.emplace_back(p.element(0).as_number(), p.element(1).as_number(), p.size() == 3 ? p.element(2).as_number() : 0.0);
  }
  return out;
}

void parse_triad(const ConfigNode& n, TriadErrors& e, bool gyro) {
  // Keys carry their units (docs/conventions.md); converted to SI here.
  const double rate_unit = gyro ? kDeg / 3600.0 : 1e-3 * kG;  // deg/h or mg
  const std::string b = gyro ? "_deg_h" : "_mg";
  if (gyro) {
    e.noise_density = n.number("noise_deg_sqrt_h", e.noise_density / (kDeg / 60.0), 0.0) * kDeg / 60.0;
  } else {
    e.noise_density = n.number("noise_ug_sqrt_hz", e.noise_density / (1e-6 * kG), 0.0) * 1e-6 * kG;
  }
  e.bias_turn_on_sigma = n.number("bias_turn_on" + b, e.bias_turn_on_sigma / rate_unit, 0.0) * rate_unit;
  e.bias_instability_sigma = n.number("bias_instability" + b, e.bias_instability_sigma / rate_unit, 0.0) * rate_unit;
  e.bias_correlation_s = n.number("bias_correlation_s", e.bias_correlation_s, 1e-3);
  if (gyro) {
    e.bias_random_walk = n.number("bias_random_walk_deg_h_sqrt_s", e.bias_random_walk / rate_unit, 0.0) * rate_unit;
  } else {
    e.bias_random_walk = n.number("bias_random_walk_mg_sqrt_s", e.bias_random_walk / rate_unit, 0.0) * rate_unit;
  }
  e.scale_factor_sigma = n.number("scale_factor_ppm", e.scale_factor_sigma * 1e6, 0.0, 1e5) * 1e-6;
  e.misalignment_sigma = n.number("misalignment_deg", e.misalignment_sigma / kDeg, 0.0, 10.0) * kDeg;
  if (gyro) {
    e.range = n.number("range_deg_s", e.range / kDeg, 0.0) * kDeg;
    e.lsb = n.number("lsb_deg_s", e.lsb / kDeg, 0.0) * kDeg;
  } else {
    e.range = n.number("range_g", e.range / kG, 0.0) * kG;
    e.lsb = n.number("lsb_mg", e.lsb / (1e-3 * kG), 0.0) * 1e-3 * kG;
  }
  n.reject_unknown_keys();
}

void parse_gait(const ConfigNode& n, GaitParameters& g) {
  g.speed_mps = n.number("speed_mps", g.speed_mps, 0.2, 3.0);
  g.reference_speed_mps = n.number("reference_speed_mps", g.reference_speed_mps, 0.2, 3.0);
  g.stride_time_s = n.number("stride_time_s", g.stride_time_s, 0.5, 3.0);
  g.stance_fraction = n.number("stance_fraction", g.stance_fraction, 0.1, 0.8);
  g.min_stance_s = n.number("min_stance_s", g.min_stance_s, 0.05, 2.0);
  g.max_stance_s = n.number("max_stance_s", g.max_stance_s, g.min_stance_s, 5.0);
  g.clearance_m = n.number("clearance_m", g.clearance_m, 0.0, 0.5);
  g.toe_off_pitch_rad = n.number("toe_off_pitch_deg", g.toe_off_pitch_rad / kDeg, 0.0, 80.0) * kDeg;
  g.heel_strike_pitch_rad = n.number("heel_strike_pitch_deg", g.heel_strike_pitch_rad / kDeg, 0.0, 80.0) * kDeg;
  g.roll_rad = n.number("roll_deg", g.roll_rad / kDeg, 0.0, 30.0) * kDeg;
  g.heel_strike_g = n.number("heel_strike_g", g.heel_strike_g, 0.0, 20.0);
  g.heel_strike_hz = n.number("heel_strike_hz", g.heel_strike_hz, 5.0, 200.0);
  g.heel_strike_s = n.number("heel_strike_s", g.heel_strike_s, 0.005, 0.2);
  g.foot_flat_s = n.number("foot_flat_s", g.foot_flat_s, 0.0, 0.3);
  g.heel_rocker_fraction = n.number("heel_rocker_fraction", g.heel_rocker_fraction, 0.0, 0.9);
  g.forefoot_rocker_fraction = n.number("forefoot_rocker_fraction", g.forefoot_rocker_fraction, 0.0, 0.9);
  if (g.heel_rocker_fraction + g.forefoot_rocker_fraction > 0.95)
    n.fail("forefoot_rocker_fraction", "the rockers leave no foot-flat (heel_rocker_fraction + forefoot_rocker_fraction > 0.95)");
  g.midstance_roll_rad_s = n.number("midstance_roll_deg_s", g.midstance_roll_rad_s / kDeg, 0.0, 100.0) * kDeg;
  g.midstance_roll_fraction = n.number("midstance_roll_fraction", g.midstance_roll_fraction, 0.0, 0.9);
  g.rollover_radius_m = n.number("rollover_radius_m", g.rollover_radius_m, 0.0, 1.0);
  g.sensor_height_m = n.number("sensor_height_m", g.sensor_height_m, 0.0, 0.5);
  g.sensor_ahead_m = n.number("sensor_ahead_m", g.sensor_ahead_m, -0.3, 0.3);
  g.stance_wobble_rad_s = n.number("stance_wobble_deg_s", g.stance_wobble_rad_s / kDeg, 0.0, 60.0) * kDeg;
  g.stance_wobble_hz = n.number("stance_wobble_hz", g.stance_wobble_hz, 0.5, 50.0);
  g.rest_creep_tilt_rad = n.number("rest_creep_tilt_deg", g.rest_creep_tilt_rad / kDeg, 0.0, 5.0) * kDeg;
  g.rest_creep_turn_rad = n.number("rest_creep_turn_deg", g.rest_creep_turn_rad / kDeg, 0.0, 5.0) * kDeg;
  g.rest_creep_period_s = n.number("rest_creep_period_s", g.rest_creep_period_s, 0.5, 600.0);
  g.turn_pivot_fraction = n.number("turn_pivot_fraction", g.turn_pivot_fraction, 0.0, 1.0);
  g.start_still_s = n.number("start_still_s", g.start_still_s, 0.5, 600.0);
  g.end_still_s = n.number("end_still_s", g.end_still_s, 0.5, 600.0);
  n.reject_unknown_keys();
}

void parse_magnetometer(const ConfigNode& n, MagnetometerParameters& m) {
  m.enabled = n.boolean("errors", m.enabled);
  m.noise_uT = n.number("noise_uT", m.noise_uT, 0.0);
  m.hard_iron_sigma_uT = n.number("hard_iron_sigma_uT", m.hard_iron_sigma_uT, 0.0);
  if (n.has("hard_iron_uT")) {
    m.hard_iron_given = true;
    m.hard_iron_uT = vector3(n, "hard_iron_uT");
  }
  m.soft_iron_sigma = n.number("soft_iron_sigma", m.soft_iron_sigma, 0.0, 0.5);
  m.misalignment_sigma_rad = n.number("misalignment_deg", m.misalignment_sigma_rad / kDeg, 0.0, 10.0) * kDeg;
  m.range_uT = n.number("range_uT", m.range_uT, 0.0);
  m.lsb_uT = n.number("lsb_uT", m.lsb_uT, 0.0);
  if (n.has("sensor_seed")) m.sensor_seed = n.unsigned_integer("sensor_seed", 0);
  n.reject_unknown_keys();
}

AnomalySpec parse_anomaly(const ConfigNode& n) {
  AnomalySpec a;
  a.where = n.where();
  const std::string type = n.choice("type", "", {"dipole", "dipole_field", "rail"});
  a.name = n.text("name", type);
  if (type == "dipole") {
    a.type = AnomalySpec::Type::dipole;
    if (n.has("position_m")) {
      a.has_position = true;
      a.position_m = vector3(n, "position_m");
    } else {
      a.at_path_m = n.required_number("at_path_m", 0.0);
      a.lateral_m = n.number("lateral_m", 0.0);
      a.depth_m = n.number("depth_m", a.depth_m, -10.0, 10.0);
    }
    a.moment_Am2 = n.has("moment_Am2") ? vector3(n, "moment_Am2") : a.moment_Am2;
  } else {
    a.type = type == "rail" ? AnomalySpec::Type::rail : AnomalySpec::Type::dipole_field;
    if (n.has("points_m")) {
      a.points_m = points(n, "points_m");
      if (a.points_m.size() < 2 + (a.type == AnomalySpec::Type::dipole_field ? 1u : 0u))
        n.fail("points_m", "too few points");
    } else {
      a.context = n.required_text("context");
    }
    a.seed = n.unsigned_integer("seed", 1);
    if (a.type == AnomalySpec::Type::dipole_field) {
      if (n.has("footprint")) {
        if (a.context.empty()) n.fail("footprint", "needs a context (points_m is its own footprint)");
        if (n.choice("footprint", "box", {"box", "steps"}) == "steps") a.footprint = AnomalySpec::Footprint::steps;
      }
      a.margin_m = n.number("margin_m", a.margin_m, 0.0, 100.0);
      if (a.footprint == AnomalySpec::Footprint::steps && a.margin_m <= 0.0)
        n.fail("margin_m", "must be > 0 with footprint: steps");
      a.density_per_m2 = n.number("density_per_m2", a.density_per_m2, 0.0, 100.0);  // 100: a 10-cm mesh
      a.moment_sigma_Am2 = n.number("moment_sigma_Am2", a.moment_sigma_Am2, 0.0);
      a.z_min_m = n.number("z_min_m", a.z_min_m, -20.0, 20.0);
      a.z_max_m = n.number("z_max_m", a.z_max_m, a.z_min_m, 20.0);
      a.min_distance_m = n.number("min_distance_m", a.min_distance_m, 0.01, 10.0);
    } else {
      a.amplitude_uT = n.number("amplitude_uT", a.amplitude_uT, 0.0);
      a.wavelength_m = n.number("wavelength_m", a.wavelength_m, 1.0);
      a.decay_m = n.number("decay_m", a.decay_m, 0.1);
      a.lateral_m = n.number("lateral_m", 1.5);
      a.height_m = n.number("height_m", a.height_m);
      a.current_A = n.number("current_A", a.current_A);
      a.min_distance_m = n.number("min_distance_m", a.min_distance_m, 0.01, 10.0);
    }
  }
  n.reject_unknown_keys();
  return a;
}

// A winding trail: pieces of random length, each straight or an arc of random radius, with
// a grade that undulates around the mean and adds up exactly to the requested climb.
void expand_trail(const ConfigNode& n, Segment base, std::vector<Segment>& out) {
  const double length = n.required_number("length_m", 1.0, 1e6);
  const double climb = n.number("climb_m", 0.0, -10000.0, 10000.0);
  RandomSource rng(n.unsigned_integer("seed", 1));
  const double r_min = n.number("min_radius_m", 15.0, 2.0);
  const double r_max = n.number("max_radius_m", 120.0, r_min);
  const double p_min = n.number("min_piece_m", 10.0, 1.0);
  const double p_max = n.number("max_piece_m", 60.0, p_min);
  const double max_turn = n.number("max_turn_deg", 90.0, 1.0, 360.0) * kDeg;
  const double straight = n.number("straight_fraction", 0.3, 0.0, 1.0);
  const double grade_sd = n.number("grade_sd", 0.03, 0.0, 0.5);
  const std::size_t first = out.size();
  double done = 0.0, rise = 0.0;
  while (done < length - 1e-9) {
    Segment s = base;
    s.length_m = std::min(rng.uniform(p_min, p_max), length - done);
    if (rng.uniform() >= straight) {
      s.type = Segment::Type::arc;
      const double r = r_min * std::pow(r_max / r_min, rng.uniform());  // log-uniform radius
      double k = (rng.uniform() < 0.5 ? -1.0 : 1.0) / r;
      if (std::abs(k) * s.length_m > max_turn) k = std::copysign(max_turn / s.length_m, k);
      s.curvature = k;
    }
    s.climb_m = (climb / length + rng.gaussian(grade_sd)) * s.length_m;
    rise += s.climb_m;
    done += s.length_m;
    out.push_back(s);
  }
  // Spread the difference to the requested climb in proportion to length.
  for (std::size_t i = first; i < out.size(); ++i) out[i].climb_m += (climb - rise) * out[i].length_m / length;
}

void parse_segment(const ConfigNode& n, Scenario& sc, std::string& context, std::vector<Segment>& out) {
  const std::string type =
      n.choice("type", "", {"straight", "arc", "circle", "waypoints", "trail", "stairs", "stop", "lift"});
  context = n.text("context", context);
  Segment s;
  s.where = n.where();
  s.context = context;
  if (type != "stop" && type != "lift") s.speed_mps = n.number("speed_mps", 0.0, 0.2, 3.0);
  if (n.has("heading_deg") && type != "waypoints" && type != "trail" && type != "lift") {
    s.has_heading = true;
    s.heading_rad = yaw_from_compass_deg(n.number("heading_deg", 0.0, -360.0, 720.0));
  }
  if (type == "straight") {
    s.length_m = n.required_number("length_m", 0.1, 1e6);
    s.climb_m = n.number("climb_m", 0.0, -s.length_m, s.length_m);
    out.push_back(s);
  } else if (type == "arc" || type == "circle") {
    const double r = n.required_number("radius_m", 0.5, 1e5);
    double angle;
    if (type == "arc") {
      angle = n.required_number("angle_deg", -3600.0, 3600.0);  // positive = right (clockwise)
      if (angle == 0.0) n.fail("angle_deg", "must not be 0");
    } else {
      const double turns = n.number("turns", 1.0, 0.25, 10.0);
      angle = 360.0 * turns * (n.choice("direction", "right", {"left", "right"}) == "right" ? 1.0 : -1.0);
      s.calibration = true;
    }
    s.type = Segment::Type::arc;
    s.curvature = -std::copysign(1.0 / r, angle);
    s.length_m = r * std::abs(angle) * kDeg;
    s.climb_m = n.number("climb_m", 0.0, -s.length_m, s.length_m);
    out.push_back(s);
  } else if (type == "waypoints") {
    // Points relative to the segment's start; `frame_heading_deg` rotates them so that the
    // points' +y axis points to that compass heading (a building's corridor grid).
    const double frame = n.number("frame_heading_deg", 0.0, -360.0, 720.0) * kDeg;
    const auto pts = points(n, "points_m");
    Eigen::Vector3d prev = Eigen::Vector3d::Zero();
    for (const auto& p0 : pts) {
      const Eigen::Vector3d p(std::cos(frame) * p0.x() + std::sin(frame) * p0.y(),
                              -std::sin(frame) * p0.x() + std::cos(frame) * p0.y(), p0.z());
      const Eigen::Vector3d d = p - prev;
      Segment w = s;
      w.length_m = d.head<2>().norm();
      if (w.length_m < 0.1) n.fail("points_m", "consecutive points closer than 0.1 m");
      w.has_heading = true;
      w.heading_rad = std::atan2(d.y(), d.x());
      w.climb_m = d.z();
      out.push_back(w);
      prev = p;
    }
  } else if (type == "trail") {
    expand_trail(n, s, out);
  } else if (type == "stairs") {
    s.type = Segment::Type::stairs;
    s.steps = static_cast<int>(n.required_number("steps", 1, 1000));
    const double rise = n.number("rise_m", 0.17, 0.05, 0.3);
    const double going = n.number("going_m", 0.28, 0.15, 0.5);
    const bool up = n.choice("direction", "up", {"up", "down"}) == "up";
    s.length_m = s.steps * going;
    s.climb_m = (up ? 1.0 : -1.0) * s.steps * rise;
    out.push_back(s);
  } else if (type == "lift") {
    // The instrumented foot raised straight up and put down where it was, `count` times (a
    // slow foot that is not still: it must give no footfall in the air).
    s.type = Segment::Type::lift;
    s.lift_height_m = n.required_number("height_m", 0.05, 1.5);
    s.duration_s = n.number("duration_s", 2.0, 0.3, 30.0);
    s.rest_s = n.number("rest_s", 1.0, 0.1, 60.0);
    const int count = static_cast<int>(n.number("count", 1, 1, 1000));
    for (int i = 0; i < count; ++i) out.push_back(s);
  } else {
    s.type = Segment::Type::stop;
    s.duration_s = n.required_number("duration_s", 0.1, 86400.0);
    out.push_back(s);
  }
  n.reject_unknown_keys();
  (void)sc;
}

}  // namespace

const char* imu_sampling_name(ImuSampling s) { return s == ImuSampling::average ? "average" : "point"; }

std::optional<ImuSampling> imu_sampling_from_name(std::string_view name) {
  if (name == "point") return ImuSampling::point;
  if (name == "average") return ImuSampling::average;
  return std::nullopt;
}

namespace {

Scenario from_root(const ConfigNode& root) {
  Scenario sc;
  sc.file = root.file();
  sc.name = root.text("name", "scenario");
  sc.seed = root.unsigned_integer("seed", 1);
  sc.rate_hz = root.number("rate_hz", 200.0, 60.0, 1000.0);
  if (auto site = root.find_child("site")) sc.site = read_site(*site, sc.site);
  if (auto gait = root.find_child("gait")) parse_gait(*gait, sc.gait);
  if (auto imu = root.find_child("imu")) {
    sc.imu.enabled = imu->boolean("errors", true);
    const std::string sampling = imu->text("sampling", "point");
    const auto s = imu_sampling_from_name(sampling);
    if (!s) imu->fail("sampling", "expected point or average, got '" + sampling + "'");
    sc.imu.sampling = *s;
    if (auto d = imu->find_child("dropouts")) {
      auto& dr = sc.imu.dropouts;
      dr.per_minute = d->number("per_minute", dr.per_minute, 0.0, 600.0);
      dr.mean_s = d->number("mean_s", dr.mean_s, 1e-3, 60.0);
      dr.max_s = d->number("max_s", dr.max_s, 1e-3, 600.0);
      d->reject_unknown_keys();
    }
    if (auto g = imu->find_child("gyro")) parse_triad(*g, sc.imu.gyro, true);
    if (auto a = imu->find_child("accel")) parse_triad(*a, sc.imu.accel, false);
    imu->reject_unknown_keys();
  }
  if (auto mag = root.find_child("magnetometer")) parse_magnetometer(*mag, sc.magnetometer);
  sc.start_heading_rad = yaw_from_compass_deg(root.number("start_heading_deg", 0.0, -360.0, 720.0));
  const ConfigNode segs = root.child("segments");
  if (!segs.is_sequence() || segs.size() == 0) segs.fail("", "expected a non-empty list of segments");
  std::string context = "outdoor";
  for (std::size_t i = 0; i < segs.size(); ++i) parse_segment(segs.element(i), sc, context, sc.segments);
  if (auto an = root.find_child("anomalies")) {
    if (!an->is_sequence()) an->fail("", "expected a list of anomalies");
    for (std::size_t i = 0; i < an->size(); ++i) sc.anomalies.push_back(parse_anomaly(an->element(i)));
  }
  root.reject_unknown_keys();
  for (const auto& s : sc.segments)
    if (sc.context_index(s.context) < 0) sc.contexts.push_back(s.context);
  for (const auto& a : sc.anomalies)
    if (!a.context.empty() && sc.context_index(a.context) < 0)
      throw ConfigError(a.where + ": anomaly context '" + a.context + "' is used by no segment");
  return sc;
}

}  // namespace

ImuErrorParameters::ImuErrorParameters() : gyro(nimu_gyro()), accel(mems_accel()) {}

Scenario Scenario::load(const std::string& path) { return from_root(ConfigNode::load_file(path)); }

Scenario Scenario::parse(const std::string& text, const std::string& origin) {
  return from_root(ConfigNode::parse(text, origin));
}

int Scenario::context_index(const std::string& name) const {
  const auto it = std::find(contexts.begin(), contexts.end(), name);
  return it == contexts.end() ? -1 : static_cast<int>(it - contexts.begin());
}

}  // namespace pdrnav::sim
