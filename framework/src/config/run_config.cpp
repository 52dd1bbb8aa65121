#include "pdrnav/config/run_config.hpp"

#include "pdrnav/config/site_config.hpp"

#include <filesystem>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace pdrnav {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Reads an angle-valued key given in degrees into radians, keeping the default.
double degrees(const ConfigNode& n, const std::string& key, double default_rad, double min_deg = 0.0,
               double max_deg = kInf) {
  return n.number(key, default_rad / kDeg, min_deg, max_deg) * kDeg;
}

void read_alignment(const ConfigNode& n, AlignmentParameters& p) {
  p.duration_s = n.number("duration_s", p.duration_s, 0.05, 60.0);
  p.min_stance_s = n.number("min_stance_s", p.min_stance_s, 0.01, 10.0);
  p.max_accel_dev_mps2 = n.number("max_accel_deviation_mps2", p.max_accel_dev_mps2, 0.01, 10.0);
  p.initial_heading_deg = n.number("initial_heading_deg", p.initial_heading_deg, -360.0, 360.0);
  n.reject_unknown_keys();
}

void read_timing(const ConfigNode& n, TimingParameters& p) {
  p.max_gap_s = n.number("max_gap_s", p.max_gap_s, 1e-4, 10.0);
  p.max_step_s = n.number("max_step_s", p.max_step_s, 1e-4, 10.0);
  p.min_dt_fraction = n.number("min_dt_fraction", p.min_dt_fraction, 0.0, 1.0);
  p.clock_jump_s = n.number("clock_jump_s", p.clock_jump_s, 0.05, 1e6);
  p.min_rate_hz = n.number("min_rate_hz", p.min_rate_hz, 1.0, 1e5);
  p.max_bridge_s = n.number("max_bridge_s", p.max_bridge_s, 0.0, 60.0);
  p.bridge_heading_sigma_rad_s = degrees(n, "bridge_heading_sigma_deg_s", p.bridge_heading_sigma_rad_s, 0.0, 1000.0);
  if (p.max_step_s < p.max_gap_s) n.fail("max_step_s", "must not be smaller than max_gap_s");
  n.reject_unknown_keys();
}

void read_detector(const ConfigNode& n, DetectorParameters& p) {
  p.window_s = n.number("window_s", p.window_s, 1e-3, 1.0);
  p.sigma_accel_mps2 = n.number("sigma_accel_mps2", p.sigma_accel_mps2, 1e-6, 10.0);
  p.sigma_gyro_rad_s = degrees(n, "sigma_gyro_deg_s", p.sigma_gyro_rad_s, 1e-6, 100.0);
  p.threshold = n.number("threshold", p.threshold, 1e-3, 1e15);
  p.adaptive = n.boolean("adaptive", p.adaptive);
  p.adaptive_max_threshold = n.number("adaptive_max_threshold", p.adaptive_max_threshold, 1e-3, 1e15);
  p.adaptive_fraction = n.number("adaptive_fraction", p.adaptive_fraction, 0.0, 1.0);
  p.adaptive_horizon_s = n.number("adaptive_horizon_s", p.adaptive_horizon_s, 0.1, 60.0);
  p.min_stance_s = n.number("min_stance_s", p.min_stance_s, 0.0, 10.0);
  p.velocity_gate_chi2 = n.number("velocity_gate_chi2", p.velocity_gate_chi2, 0.0, 1e6);
  p.velocity_gate_max_s = n.number("velocity_gate_max_s", p.velocity_gate_max_s, 0.0, 3600.0);
  p.stance_motion_window_s = n.number("stance_motion_window_s", p.stance_motion_window_s, 0.0, 10.0);
  p.stance_max_velocity_mps = n.number("stance_max_velocity_mps", p.stance_max_velocity_mps, 0.01, 10.0);
  if (p.adaptive_max_threshold < p.threshold)
    n.fail("adaptive_max_threshold", "must not be smaller than threshold");
  n.reject_unknown_keys();
}

void read_filter(const ConfigNode& n, FilterParameters& p) {
  p.gravity_mps2 = n.number("gravity_mps2", p.gravity_mps2, 0.0, 20.0);
  if (p.gravity_mps2 != 0.0 && p.gravity_mps2 < 9.7) n.fail("gravity_mps2", "expected 0 (measure at alignment) or 9.7-9.9");
  p.accel_noise_mps2 = n.number("accel_noise_mps2", p.accel_noise_mps2, 1e-6, 100.0);
  p.gyro_noise_rad_s = degrees(n, "gyro_noise_deg_s", p.gyro_noise_rad_s, 1e-6, 100.0);
  p.accel_bias_walk_mps2_sqrt_s = n.number("accel_bias_walk_mps2_sqrt_s", p.accel_bias_walk_mps2_sqrt_s, 0.0, 1.0);
  p.gyro_bias_walk_rad_s_sqrt_s = degrees(n, "gyro_bias_walk_deg_s_sqrt_s", p.gyro_bias_walk_rad_s_sqrt_s, 0.0, 10.0);
  p.zupt_noise_mps = n.number("zupt_noise_mps", p.zupt_noise_mps, 1e-6, 10.0);
  p.rolling_height_m = n.number("rolling_height_m", p.rolling_height_m, 0.0, 0.5);
  p.rolling_height_sigma_m = n.number("rolling_height_sigma_m", p.rolling_height_sigma_m, 0.0, 0.5);
  p.rolling_height_walk_m_sqrt_s = n.number("rolling_height_walk_m_sqrt_s", p.rolling_height_walk_m_sqrt_s, 0.0, 0.1);
  p.zupt_lever_arm_m = n.number("zupt_lever_arm_m", p.zupt_lever_arm_m, 0.0, 2.0);
  p.zaru = n.boolean("zaru", p.zaru);
  p.zaru_min_stance_s = n.number("zaru_min_stance_s", p.zaru_min_stance_s, 0.0, 3600.0);
  p.zaru_block_s = n.number("zaru_block_s", p.zaru_block_s, 1e-3, 10.0);
  p.zaru_noise_rad_s = degrees(n, "zaru_noise_deg_s", p.zaru_noise_rad_s, 1e-6, 100.0);
  p.saturated_rate_sigma_rad_s = degrees(n, "saturated_rate_sigma_deg_s", p.saturated_rate_sigma_rad_s, 0.0, 10000.0);
  p.initial_tilt_sigma_rad = degrees(n, "initial_tilt_sigma_deg", p.initial_tilt_sigma_rad, 1e-6, 90.0);
  p.initial_heading_sigma_rad = degrees(n, "initial_heading_sigma_deg", p.initial_heading_sigma_rad, 1e-6, 180.0);
  p.initial_accel_bias_sigma_mps2 = n.number("initial_accel_bias_sigma_mps2", p.initial_accel_bias_sigma_mps2, 1e-9, 10.0);
  p.initial_gyro_bias_sigma_rad_s = degrees(n, "initial_gyro_bias_sigma_deg_s", p.initial_gyro_bias_sigma_rad_s, 1e-9, 100.0);
  n.reject_unknown_keys();
}
void read_contexts(const ConfigNode& n, const std::optional<ConfigNode>& aiding, RunConfig& rc) {
  ContextConfig& c = rc.contexts;
  c.initial = n.text("initial", c.initial);
  c.hysteresis_s = n.number("hysteresis_s", c.hysteresis_s, 0.0, 3600.0);
  c.min_confidence = n.number("min_confidence", c.min_confidence, 0.0, 1.0);
  rc.classifier = n.find_child("classifier");
  if (rc.classifier && !rc.classifier->is_map())
    n.fail("classifier", "expected a mapping with type, library, optional, params");
  c.min_dwell_s = n.number("min_dwell_s", c.min_dwell_s, 0.0, 3600.0);
  std::optional<ConfigNode> instances;
  if (aiding && aiding->has("instances")) instances = aiding->child("instances");
  if (auto active = n.find_child("active")) {
    if (!active->is_map()) active->fail("", "expected a mapping: context -> [instance, ...]");
    for (const std::string& context : active->keys()) {
      std::vector<std::string> names = active->texts(context);
      for (const auto& name : names)
        if (!instances || !instances->has(name))
          active->fail(context, "instance '" + name + "' is not defined under aiding.instances");
      c.active[context] = std::move(names);
    }
  }
  ContextConfig probe = c;
  probe.initial = "unknown";
  if (!ContextManager(probe).knows(c.initial)) n.fail("initial", "unknown context '" + c.initial + "'");
  n.reject_unknown_keys();
}
}  // namespace

void read_live(const ConfigNode& n, LiveConfig& l) {
  if (auto m = n.find_child("map_overlay")) {
    if (!m->is_map()) m->fail("", "expected a mapping with image, south_west and north_east");
    MapOverlayConfig o;
    o.image = m->required_text("image");
    if (o.image.empty()) m->fail("image", "names the overlay's image file");
    const std::filesystem::path image(o.image);
    if (image.is_relative() && !n.file().empty())
      o.image = (std::filesystem::path(n.file()).parent_path() / image).lexically_normal().string();
    auto corner = [&m](const char* key) {
      const std::vector<double> v = m->numbers(key, 2);
      const geo::GeodeticPoint p{v[0], v[1], 0.0};
      try {
        geo::validate_geodetic_point(p);
      } catch (const std::invalid_argument& e) {
        m->fail(key, std::string("expected [lat_deg, lon_deg]: ") + e.what());
      }
      return p;
    };
    o.south_west = corner("south_west");
    o.north_east = corner("north_east");
    if (!(o.north_east.lat_deg > o.south_west.lat_deg && o.north_east.lon_deg > o.south_west.lon_deg))
      m->fail("north_east", "must be north and east of south_west");
    m->reject_unknown_keys();
    l.map_overlay = o;
  }
  l.status_period_s = n.number("status_period_s", l.status_period_s, 0.05, 3600.0);
  l.silent_after_s = n.number("silent_after_s", l.silent_after_s, 0.1, 3600.0);
  if (auto walkers = n.find_child("walkers")) {
    if (!walkers->is_sequence()) walkers->fail("", "expected a list of walkers (name, optional sensor)");
    for (std::size_t i = 0; i < walkers->size(); ++i) {
      const ConfigNode w = walkers->element(i);
      LiveWalkerConfig walker;
      walker.name = w.required_text("name");
      if (walker.name.empty() || walker.name.size() > 64) w.fail("name", "a walker name has 1 to 64 characters");
      for (const auto& other : l.walkers)
        if (other.name == walker.name) w.fail("name", "walker '" + walker.name + "' is listed twice");
      walker.sensor = w.text("sensor", "");
      w.reject_unknown_keys();
      l.walkers.push_back(walker);
    }
  }
  n.reject_unknown_keys();
}

RunConfig run_config_from(const ConfigNode& root) {
  RunConfig c;
  c.source = root.file();
  const long version = root.integer("version", 1, 1, 1);
  (void)version;
  if (auto input = root.find_child("input")) {
    c.sensor_profile = input->text("sensor", "");
    c.skip_bad_rows = input->boolean("skip_bad_rows", false);
    input->reject_unknown_keys();
  }
  if (auto pdr = root.find_child("pdr")) {
    if (auto n = pdr->find_child("alignment")) read_alignment(*n, c.pdr.alignment);
    if (auto n = pdr->find_child("timing")) read_timing(*n, c.pdr.timing);
    if (auto n = pdr->find_child("detector")) read_detector(*n, c.pdr.detector);
    if (auto n = pdr->find_child("filter")) read_filter(*n, c.pdr.filter);
    pdr->reject_unknown_keys();
  }
  if (auto site = root.find_child("site")) c.site = read_site(*site);
  if (auto origin = root.find_child("origin")) {
    if (!origin->is_map()) origin->fail("", "expected a mapping with lat_deg, lon_deg and optional alt_m");
    geo::GeodeticPoint o;
    o.lat_deg = origin->required_number("lat_deg", -90.0, 90.0);
    o.lon_deg = origin->required_number("lon_deg", -180.0, 180.0);
    o.alt_m = origin->number("alt_m", 0.0);
    origin->reject_unknown_keys();
    c.origin = o;
  }
  c.aiding = root.find_child("aiding");
  if (auto contexts = root.find_child("contexts")) read_contexts(*contexts, c.aiding, c);
  // Without a contexts.active map every instance is active everywhere, in the order written,
  // so a deployment with one aid needs no context section at all.
  if (c.contexts.active.empty() && c.aiding && c.aiding->has("instances")) {
    const std::vector<std::string> all = c.aiding->child("instances").keys();
    for (const auto& context : ContextManager(c.contexts).contexts()) c.contexts.active[context] = all;
  }
  if (auto live = root.find_child("live")) {
    read_live(*live, c.live);
    if (c.live.map_overlay && !c.origin)
      live->fail("map_overlay", "needs the deployment's origin (lat_deg, lon_deg): the map is the ENU frame around it");
  }
  root.reject_unknown_keys();
  return c;
}

RunConfig load_run_config(const std::string& file) { return run_config_from(ConfigNode::load_file(file)); }

}  // namespace pdrnav
