#include "pdrnav/config/effective_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "pdrnav/aiding/isolated_plugin_process.hpp"
#include "pdrnav/aiding/plugin_definition.hpp"
#include "pdrnav/aiding/plugin_error.hpp"
#include "pdrnav/common/json_provenance.hpp"
#include "pdrnav/common/json_writer.hpp"

namespace pdrnav {

namespace {

namespace fs = std::filesystem;

constexpr double kStandardGravity = 9.80665;  // m/s^2 per g, as sensor_profile.cpp

// The loaders' own conversions, so that printed values convert back to the same SI ones:
// run_config.cpp multiplies degrees by (pi / 180), sensor_profile.cpp by pi and then divides
// by 180, and takes accel_range_g times standard gravity.
double config_deg_to_rad(double deg) { return deg * (std::numbers::pi / 180.0); }
double profile_deg_to_rad(double deg) { return deg * std::numbers::pi / 180.0; }
double profile_g_to_mps2(double g) { return g * kStandardGravity; }

// The value in file units to print for a stored SI one: the shortest decimal that the
// loader's conversion turns back into exactly `stored` (0.1 deg, not 0.09999999999999999),
// else the nearest double that does.
double file_value_for(double stored, double per_file_unit, double (*to_stored)(double)) {
  const double approx = stored / per_file_unit;
  for (int digits = 1; digits <= std::numeric_limits<double>::max_digits10; ++digits) {
    std::array<char, 64> buf{};
    const auto out = std::to_chars(buf.data(), buf.data() + buf.size(), approx, std::chars_format::general, digits);
    double d = 0.0;
    std::from_chars(buf.data(), out.ptr, d);
    if (to_stored(d) == stored) return d;
  }
  double up = approx, down = approx;
  for (int i = 0; i < 8; ++i) {
    up = std::nextafter(up, std::numeric_limits<double>::infinity());
    down = std::nextafter(down, -std::numeric_limits<double>::infinity());
    if (to_stored(up) == stored) return up;
    if (to_stored(down) == stored) return down;
  }
  return approx;  // no double maps back exactly: within an ulp
}

double config_degrees(double rad) { return file_value_for(rad, std::numbers::pi / 180.0, config_deg_to_rad); }
double profile_degrees(double rad) { return file_value_for(rad, std::numbers::pi / 180.0, profile_deg_to_rad); }

// The shortest text that reads back to the same double, with the exponent as people write it
// (2e5, 1e-4; to_chars gives 2e+05, 1e-04).
std::string shortest(double v) {
  std::array<char, 64> buf{};
  const auto out = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  std::string s(buf.data(), out.ptr);
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  std::string exponent = s.substr(e + 1);
  const bool negative = exponent[0] == '-';
  if (exponent[0] == '-' || exponent[0] == '+') exponent.erase(0, 1);
  exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
  return s.substr(0, e + 1) + (negative ? "-" : "") + exponent;
}

// One tree, two spellings: the YAML text (with comments) and the JSON object are written by
// the same code, so they cannot disagree.
class TreeWriter {
 public:
  virtual ~TreeWriter() = default;
  virtual void key(const std::string& k) = 0;
  virtual void begin_map() = 0;
  virtual void end_map() = 0;
  virtual void begin_list(bool flow) = 0;
  virtual void end_list() = 0;
  virtual void number(double v) = 0;
  virtual void integer(long long v) = 0;
  virtual void boolean(bool b) = 0;
  virtual void text(const std::string& s) = 0;
  // A plugin subtree's scalar, untyped as YAML gives it.
  virtual void given_scalar(const std::string& s) = 0;
  virtual void null() = 0;
  // A note on the line of what was written last (YAML only).
  virtual void comment(const std::string& c) = 0;
};

class YamlTreeWriter final : public TreeWriter {
 public:
  void key(const std::string& k) override { e_ << YAML::Key << k << YAML::Value; }
  void begin_map() override { e_ << YAML::BeginMap; }
  void end_map() override { e_ << YAML::EndMap; }
  void begin_list(bool flow) override {
    if (flow) e_ << YAML::Flow;
    e_ << YAML::BeginSeq;
  }
  void end_list() override { e_ << YAML::EndSeq; }
  // Numbers as the shortest text that reads back to the same double.
  void number(double v) override { e_ << shortest(v); }
  void integer(long long v) override { e_ << std::to_string(v); }
  void boolean(bool b) override { e_ << b; }
  // The emitter quotes a text YAML would read as something else ("null", "", "a: b").
  void text(const std::string& s) override { e_ << s; }
  void given_scalar(const std::string& s) override { e_ << s; }
  void null() override { e_ << YAML::Null; }
  void comment(const std::string& c) override { e_ << YAML::Comment(c); }

  std::string str() const {
    if (!e_.good()) throw std::logic_error("effective config: YAML emitter: " + e_.GetLastError());
    return std::string(e_.c_str()) + "\n";
  }

 private:
  YAML::Emitter e_;
};

class JsonTreeWriter final : public TreeWriter {
 public:
  explicit JsonTreeWriter(JsonWriter& w) : w_(w) {}
  void key(const std::string& k) override { w_.key(k); }
  void begin_map() override { w_.begin_object(); }
  void end_map() override { w_.end_object(); }
  void begin_list(bool) override { w_.begin_array(); }
  void end_list() override { w_.end_array(); }
  void number(double v) override { w_.value(v); }
  void integer(long long v) override { w_.value(v); }
  void boolean(bool b) override { w_.value(b); }
  void text(const std::string& s) override { w_.value(s); }
  // As the host and the plugins read it: a whole number, a number, true/false, else text.
  void given_scalar(const std::string& s) override {
    if (s == "true" || s == "false") {
      w_.value(s == "true");
      return;
    }
    const char* first = s.data();
    const char* last = s.data() + s.size();
    long long i = 0;
    if (const auto r = std::from_chars(first, last, i); r.ec == std::errc() && r.ptr == last) {
      w_.value(i);
      return;
    }
    double d = 0.0;
    if (const auto r = std::from_chars(first, last, d); r.ec == std::errc() && r.ptr == last && std::isfinite(d)) {
      w_.value(d);
      return;
    }
    w_.value(s);
  }
  void null() override { w_.null(); }
  void comment(const std::string&) override {}

 private:
  JsonWriter& w_;
};

// A plugin's subtree exactly as written (the host cannot know a plugin's defaults).
void write_as_given(TreeWriter& w, const ConfigNode& n) {
  if (n.is_map()) {
    w.begin_map();
    for (const std::string& k : n.keys()) {
      w.key(k);
      if (n.has(k)) {
        write_as_given(w, n.child(k));
      } else {
        w.null();
      }
    }
    w.end_map();
  } else if (n.is_sequence()) {
    bool scalars = true;
    for (std::size_t i = 0; i < n.size(); ++i) scalars = scalars && !n.element(i).is_map() && !n.element(i).is_sequence();
    w.begin_list(scalars);
    for (std::size_t i = 0; i < n.size(); ++i) {
      const ConfigNode e = n.element(i);
      if (e.is_null()) {
        w.null();
      } else {
        write_as_given(w, e);
      }
    }
    w.end_list();
  } else if (n.is_null()) {
    w.null();
  } else {
    w.given_scalar(n.as_text());
  }
}

void write_texts(TreeWriter& w, const std::vector<std::string>& v) {
  w.begin_list(true);
  for (const auto& s : v) w.text(s);
  w.end_list();
}

// The host's keys of an aid's or the classifier's definition, with the isolation a run would
// choose (it depends on where the library is found), then the plugin's params as given.
void write_definition(TreeWriter& w, const PluginDefinition& d, const PluginRegistry& registry, const fs::path& base,
                      std::uint32_t kind) {
  std::optional<bool> isolated;
  std::string found, unresolved;
  try {
    found = plugin_file(d, registry, base).string();
    isolated = runs_isolated(d, registry, base, kind);
  } catch (const PluginError& e) {
    // Not on this machine's search path now: a run decides (or fails) when it looks.
    unresolved = e.message();
    if (!d.isolation.empty()) isolated = d.isolation == "process";
  }
  w.begin_map();
  w.key("type");
  w.text(d.type);
  w.key("library");
  w.text(d.library);
  w.key("optional");
  w.boolean(d.optional);
  if (!unresolved.empty() && !isolated) w.comment("isolation not shown: its default depends on the library: " + unresolved);
  if (isolated) {
    w.key("isolation");
    w.text(*isolated ? "process" : "in-process");
    if (d.isolation.empty())
      w.comment(std::string("default for ") + (*isolated ? "any library but a built-in found by type: "
                                                          : "a built-in found by type: ") +
                found);
    if (*isolated) {
      w.key("timeout_ms");
      w.integer(d.timeout.value_or(IsolatedPluginProcess::kDefaultTimeout).count());
    }
  }
  if (d.timeout && !(isolated && *isolated)) {  // as given (an error once the run finds the library in-process)
    w.key("timeout_ms");
    w.integer(d.timeout->count());
  }
  w.key("params");
  if (d.params) {
    w.comment("the plugin's own, as given: it alone knows their defaults and checks them");
    write_as_given(w, *d.params);
  } else {
    w.null();
    w.comment("none given: the plugin's defaults");
  }
  w.end_map();
}

void write_aiding(TreeWriter& w, const ConfigNode& aiding, const fs::path& base) {
  const PluginRegistry registry = plugin_registry_for(aiding, base);
  w.begin_map();
  w.key("plugin_path");
  write_texts(w, aiding.texts("plugin_path"));
  w.key("instances");
  const auto instances = aiding.find_child("instances");
  if (!instances) {
    w.null();
    w.comment("none");
  } else {
    if (!instances->is_map()) aiding.fail("instances", "expected a mapping of instance name -> definition");
    w.begin_map();
    for (const std::string& name : instances->keys()) {
      w.key(name);
      write_definition(w, read_heading_aid_definition(*instances, name), registry, base, PDRNAV_KIND_HEADING_AID);
    }
    w.end_map();
  }
  aiding.reject_unknown_keys();  // as a run does once the loader has read its keys
  w.end_map();
}

void write_pdr(TreeWriter& w, const PdrParameters& p) {
  auto num = [&](const char* k, double v) {
    w.key(k);
    w.number(v);
  };
  auto deg = [&](const char* k, double rad) { num(k, config_degrees(rad)); };
  auto flag = [&](const char* k, bool b) {
    w.key(k);
    w.boolean(b);
  };
  w.begin_map();
  w.key("alignment");
  w.begin_map();
  const AlignmentParameters& a = p.alignment;
  num("duration_s", a.duration_s);
  num("min_stance_s", a.min_stance_s);
  num("max_accel_deviation_mps2", a.max_accel_dev_mps2);
  num("initial_heading_deg", a.initial_heading_deg);
  w.end_map();

  w.key("timing");
  w.begin_map();
  const TimingParameters& t = p.timing;
  num("max_gap_s", t.max_gap_s);
  num("max_step_s", t.max_step_s);
  num("min_dt_fraction", t.min_dt_fraction);
  num("clock_jump_s", t.clock_jump_s);
  num("min_rate_hz", t.min_rate_hz);
  num("max_bridge_s", t.max_bridge_s);
  deg("bridge_heading_sigma_deg_s", t.bridge_heading_sigma_rad_s);
  w.end_map();

  w.key("detector");
  w.begin_map();
  const DetectorParameters& d = p.detector;
  num("window_s", d.window_s);
  num("sigma_accel_mps2", d.sigma_accel_mps2);
  deg("sigma_gyro_deg_s", d.sigma_gyro_rad_s);
  num("threshold", d.threshold);
  flag("adaptive", d.adaptive);
  num("adaptive_max_threshold", d.adaptive_max_threshold);
  num("adaptive_fraction", d.adaptive_fraction);
  num("adaptive_horizon_s", d.adaptive_horizon_s);
  num("min_stance_s", d.min_stance_s);
  num("velocity_gate_chi2", d.velocity_gate_chi2);
  num("velocity_gate_max_s", d.velocity_gate_max_s);
  num("stance_motion_window_s", d.stance_motion_window_s);
  num("stance_max_velocity_mps", d.stance_max_velocity_mps);
  w.end_map();

  // gyro_ and accel_saturation are not here: they come from the sensor profile's ranges.
  w.key("filter");
  w.begin_map();
  const FilterParameters& f = p.filter;
  num("gravity_mps2", f.gravity_mps2);
  num("accel_noise_mps2", f.accel_noise_mps2);
  deg("gyro_noise_deg_s", f.gyro_noise_rad_s);
  num("accel_bias_walk_mps2_sqrt_s", f.accel_bias_walk_mps2_sqrt_s);
  deg("gyro_bias_walk_deg_s_sqrt_s", f.gyro_bias_walk_rad_s_sqrt_s);
  num("zupt_noise_mps", f.zupt_noise_mps);
  num("rolling_height_m", f.rolling_height_m);
  num("rolling_height_sigma_m", f.rolling_height_sigma_m);
  num("rolling_height_walk_m_sqrt_s", f.rolling_height_walk_m_sqrt_s);
  num("zupt_lever_arm_m", f.zupt_lever_arm_m);
  flag("zaru", f.zaru);
  num("zaru_min_stance_s", f.zaru_min_stance_s);
  num("zaru_block_s", f.zaru_block_s);
  deg("zaru_noise_deg_s", f.zaru_noise_rad_s);
  deg("saturated_rate_sigma_deg_s", f.saturated_rate_sigma_rad_s);
  deg("initial_tilt_sigma_deg", f.initial_tilt_sigma_rad);
  deg("initial_heading_sigma_deg", f.initial_heading_sigma_rad);
  num("initial_accel_bias_sigma_mps2", f.initial_accel_bias_sigma_mps2);
  deg("initial_gyro_bias_sigma_deg_s", f.initial_gyro_bias_sigma_rad_s);
  w.comment("a sensor profile's gyro_bias_deg_s replaces it");
  w.end_map();
  w.end_map();
}

void write_run_config(TreeWriter& w, const RunConfig& c) {
  const fs::path base = fs::path(c.source).parent_path();
  auto num = [&](const char* k, double v) {
    w.key(k);
    w.number(v);
  };
  w.begin_map();
  w.key("version");
  w.integer(1);

  w.key("input");
  w.begin_map();
  w.key("sensor");
  w.text(c.sensor_profile);
  if (c.sensor_profile.empty()) w.comment("the canonical CSV (pdrnav run --sensor overrides it)");
  w.key("skip_bad_rows");
  w.boolean(c.skip_bad_rows);
  w.end_map();

  w.key("pdr");
  write_pdr(w, c.pdr);

  w.key("site");
  if (c.site) {
    w.begin_map();
    num("lat_deg", c.site->latitude_deg);
    num("lon_deg", c.site->longitude_deg);
    num("alt_m", c.site->altitude_m);
    w.key("date");
    w.text(c.site->date);
    w.end_map();
  } else {
    w.null();
    w.comment("none: no IGRF-14 reference for the aids (pdrnav run --site gives one)");
  }

  w.key("origin");
  if (c.origin) {
    w.begin_map();
    num("lat_deg", c.origin->lat_deg);
    num("lon_deg", c.origin->lon_deg);
    num("alt_m", c.origin->alt_m);
    w.end_map();
  } else {
    w.null();
    w.comment("none: the track has no lat/lon, only metres from its start (pdrnav run --origin gives one)");
  }

  w.key("aiding");
  if (c.aiding) {
    write_aiding(w, *c.aiding, base);
  } else {
    w.null();
    w.comment("none: PDR only");
  }

  w.key("contexts");
  w.begin_map();
  w.key("initial");
  w.text(c.contexts.initial);
  w.key("active");
  w.comment("context -> instances in priority order; a context not listed has none");
  w.begin_map();
  for (const auto& [context, names] : c.contexts.active) {
    w.key(context);
    write_texts(w, names);
  }
  w.end_map();
  num("hysteresis_s", c.contexts.hysteresis_s);
  num("min_dwell_s", c.contexts.min_dwell_s);
  num("min_confidence", c.contexts.min_confidence);
  w.key("classifier");
  if (c.classifier) {
    write_definition(w, read_plugin_definition(*c.classifier), plugin_registry_for(c.aiding, base), base,
                     PDRNAV_KIND_CONTEXT_CLASSIFIER);
  } else {
    w.null();
    w.comment("none: the context changes only on command");
  }
  w.end_map();

  w.key("live");
  w.comment("pdrnav live (docs/live.md)");
  w.begin_map();
  num("status_period_s", c.live.status_period_s);
  num("silent_after_s", c.live.silent_after_s);
  w.key("walkers");
  w.comment("created at start; others when their first batch arrives");
  w.begin_list(false);
  for (const auto& walker : c.live.walkers) {
    w.begin_map();
    w.key("name");
    w.text(walker.name);
    w.key("sensor");
    w.text(walker.sensor);
    w.end_map();
  }
  w.end_list();
  w.key("map_overlay");
  if (c.live.map_overlay) {
    const MapOverlayConfig& m = *c.live.map_overlay;
    w.begin_map();
    w.key("image");
    w.text(m.image);
    w.key("south_west");
    w.begin_list(true);
    w.number(m.south_west.lat_deg);
    w.number(m.south_west.lon_deg);
    w.end_list();
    w.key("north_east");
    w.begin_list(true);
    w.number(m.north_east.lat_deg);
    w.number(m.north_east.lon_deg);
    w.end_list();
    w.end_map();
  } else {
    w.null();
    w.comment("none: the browser console draws a metric grid only");
  }
  w.end_map();
  w.end_map();
}

std::string time_unit(double to_s) {
  if (to_s == 1.0) return "s";
  if (to_s == 1e-3) return "ms";
  if (to_s == 1e-6) return "us";
  return "ns";
}

std::string mag_unit(double to_uT) {
  if (to_uT == 1.0) return "uT";
  if (to_uT == 1e-3) return "nT";
  if (to_uT == 0.1) return "mG";
  return "gauss";
}

void write_column(TreeWriter& w, const SensorProfile::Column& c) {
  if (c.index >= 0) {
    w.integer(c.index);
  } else {
    w.text(c.name);
  }
}

void write_triple(TreeWriter& w, const SensorProfile::Column* c) {
  w.begin_list(true);
  for (int i = 0; i < 3; ++i) write_column(w, c[i]);
  w.end_list();
}

// [x, -y, -z] for a signed permutation (the usual case), else the rotation's rows.
void write_axes(TreeWriter& w, const Eigen::Matrix3d& m) {
  bool permutation = true;
  for (int r = 0; r < 3; ++r) {
    int ones = 0;
    for (int c = 0; c < 3; ++c) {
      if (std::abs(m(r, c)) == 1.0) ++ones;
      else if (m(r, c) != 0.0) permutation = false;
    }
    permutation = permutation && ones == 1;
  }
  if (permutation) {
    w.begin_list(true);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        if (m(r, c) != 0.0) w.text(std::string(m(r, c) < 0 ? "-" : "") + static_cast<char>('x' + c));
    w.end_list();
    return;
  }
  w.begin_list(false);
  for (int r = 0; r < 3; ++r) {
    w.begin_list(true);
    for (int c = 0; c < 3; ++c) w.number(m(r, c));
    w.end_list();
  }
  w.end_list();
}

void write_sensor_profile(TreeWriter& w, const SensorProfile& p) {
  w.begin_map();
  w.key("name");
  w.text(p.name);
  w.key("header");
  w.boolean(p.has_header);
  w.key("delimiter");
  w.text(p.delimiter == '\t' ? std::string("tab") : std::string(1, p.delimiter));
  w.key("columns");
  w.begin_map();
  if (p.time) {
    w.key("time");
    write_column(w, *p.time);
  }
  w.key("gyro");
  write_triple(w, p.gyro);
  w.key("accel");
  write_triple(w, p.accel);
  if (p.mag) {
    w.key("mag");
    write_triple(w, p.mag->data());
  }
  w.end_map();
  if (p.time && p.time_is_sample_index) {
    w.key("time_unit");
    w.text("samples");
    w.key("rate_hz");
    w.number(p.rate_hz);
  } else if (p.time) {
    w.key("time_unit");
    w.text(time_unit(p.time_to_s));
  } else {
    w.key("rate_hz");
    w.number(p.rate_hz);
  }
  w.key("gyro_unit");
  w.text(p.gyro_to_rad_s == 1.0 ? "rad/s" : "deg/s");
  w.key("accel_unit");
  w.text(p.accel_to_m_s2 == 1.0 ? "m/s^2" : "g");
  if (p.mag) {
    w.key("mag_unit");
    w.text(mag_unit(p.mag_to_uT));
  }
  w.key("axes");
  write_axes(w, p.axes_to_flu);
  w.key("gyro_range_deg_s");
  w.number(profile_degrees(p.gyro_range_rad_s));
  if (p.gyro_range_rad_s == 0.0) w.comment("unknown: clipping is not detected");
  w.key("accel_range_g");
  w.number(file_value_for(p.accel_range_mps2, kStandardGravity, profile_g_to_mps2));
  if (p.accel_range_mps2 == 0.0) w.comment("unknown: clipping is not detected");
  w.key("gyro_bias_deg_s");
  w.number(profile_degrees(p.gyro_bias_rad_s));
  if (p.gyro_bias_rad_s == 0.0) w.comment("unknown: pdr.filter.initial_gyro_bias_sigma_deg_s applies");
  w.key("mount_yaw_deg");
  if (p.mount_yaw_rad) {
    w.number(profile_degrees(*p.mount_yaw_rad));
  } else {
    w.null();
    w.comment("unknown");
  }
  w.end_map();
}

}  // namespace

std::string effective_config_yaml(const RunConfig& config, const SensorProfile* profile,
                                  const std::string& profile_file) {
  YamlTreeWriter w;
  write_run_config(w, config);
  std::string out = config.source.empty()
                        ? "# Effective configuration (the built-in defaults): every key pdrnav reads, at the value a\n"
                          "# run uses (config/reference.yaml documents each key).\n"
                        : "# Effective configuration of " + config.source +
                              ": every key pdrnav reads, at the value a run uses\n"
                              "# (defaults filled in; config/reference.yaml documents each key). It loads back as the\n"
                              "# same configuration. aiding.plugin_path, library and files in params are relative to\n"
                              "# the directory of " + config.source + ".\n";
  out += w.str();
  if (profile && profile_file.empty()) {
    out += "# Sensor profile: the canonical CSV (t,gx,gy,gz,ax,ay,az[,mx,my,mz] in s, rad/s, m/s^2, uT; body FLU)\n";
  } else if (profile) {
    YamlTreeWriter p;
    write_sensor_profile(p, *profile);
    out += "---\n# Effective sensor profile " + profile->name + " (" + profile_file +
           "): every key; loads back as the same profile\n" + p.str();
  }
  return out;
}

std::string effective_config_json(const RunConfig& config, const SensorProfile* profile,
                                  const std::string& profile_file) {
  JsonWriter json;
  JsonTreeWriter w(json);
  json.begin_object();
  write_json_provenance(json);
  // "config" is the tree itself here; the file it came from is "source".
  json.field("command", "config").field("source", config.source);
  json.key("config");
  write_run_config(w, config);
  if (profile) {
    json.field("sensor_profile_file", profile_file);
    json.key("sensor_profile");
    write_sensor_profile(w, *profile);
  }
  json.end_object();
  return json.str();
}

}  // namespace pdrnav
