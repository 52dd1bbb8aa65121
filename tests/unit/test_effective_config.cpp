// The effective configuration (`pdrnav config --print`): every shipped deployment and sensor
// profile printed and loaded back is the same configuration, field by field; an empty config
// prints the built-in defaults; angles print as the degrees that were written; plugin params
// come out as given; the default isolation is resolved as a run resolves it; and a definition
// the loader refuses is refused here too, with its file and line.
#include <gtest/gtest.h>

#include "config_errors.hpp"

#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "pdrnav/common/error.hpp"
#include "pdrnav/config/effective_config.hpp"
#include "pdrnav/config/run_config.hpp"
#include "pdrnav/io/sensor_profile.hpp"
#include "run_config_comparison.hpp"

namespace pdrnav {
namespace {

namespace fs = std::filesystem;
using testing::expect_same_run_config;
using testing::expect_same_sensor_profile;

using testing::config_error;

// Every deployment in config/ and config/examples/ (a run may leave its magnetometer
// calibration file there: that is no deployment).
std::vector<std::string> shipped_configs() {
  std::vector<std::string> out;
  for (const char* dir : {"", "/examples"})
    for (const auto& e : fs::directory_iterator(std::string(PDRNAV_CONFIG_DIR) + dir))
      if (e.path().extension() == ".yaml" && e.path().filename() != "mag-calibration.yaml")
        out.push_back(e.path().string());
  return out;
}

// Loads the printed text as if it were the original file (same name, so relative paths and
// the header are the same).
RunConfig reload(const std::string& text, const std::string& as) { return run_config_from(ConfigNode::parse(text, as)); }

TEST(EffectiveConfig, EveryShippedConfigLoadsBackTheSame) {
  const std::vector<std::string> files = shipped_configs();
  std::set<std::string> names;
  for (const auto& f : files) names.insert(fs::path(f).filename().string());
  for (const char* expected : {"pdr-only.yaml", "outdoor-trail.yaml", "indoor-hde.yaml", "tunnel-hde.yaml", "auto.yaml",
                               "reference.yaml", "context-switch.yaml"})
    EXPECT_TRUE(names.count(expected)) << expected;
  for (const auto& file : files) {
    SCOPED_TRACE(file);
    const RunConfig original = load_run_config(file);
    const std::string text = effective_config_yaml(original);
    const RunConfig back = reload(text, file);
    expect_same_run_config(original, back);
    // A fixed point: what was printed prints the same (in JSON, which has no comments: the
    // reloaded text states the defaults that the original left to the host).
    EXPECT_EQ(effective_config_json(back), effective_config_json(original));
  }
}

TEST(EffectiveConfig, TheJsonTreeIsTheSameConfiguration) {
  // JSON is YAML: the "config" object loads as a run configuration, and it is the same one.
  for (const auto& file : shipped_configs()) {
    SCOPED_TRACE(file);
    const RunConfig original = load_run_config(file);
    const std::string json = effective_config_json(original);
    EXPECT_EQ(json.rfind("{\"format_version\":1,\"pdrnav_version\":", 0), 0u) << json.substr(0, 80);
    const ConfigNode root = ConfigNode::parse(json, file);
    EXPECT_EQ(root.integer("format_version", 0), 1);
    EXPECT_EQ(root.text("source", ""), file);
    expect_same_run_config(original, run_config_from(root.child("config")), testing::Scalars::as_numbers);
  }
}

TEST(EffectiveConfig, AConfigThatSetsNothingPrintsTheDefaults) {
  const RunConfig empty = run_config_from(ConfigNode::parse("", "empty.yaml"));
  const std::string text = effective_config_yaml(empty);
  RunConfig defaults;
  defaults.source = "empty.yaml";
  EXPECT_EQ(text, effective_config_yaml(defaults));
  expect_same_run_config(defaults, reload(text, "empty.yaml"));
  // The reference's values, in its units (degrees; 1e-5 rad/s/sqrt(s) is 5.7296e-4 deg/s/sqrt(s)).
  for (const char* line : {"  sensor: \"\"", "    duration_s: 0.4\n", "    sigma_gyro_deg_s: 0.1\n", "    threshold: 2e5\n",
                           "    adaptive_max_threshold: 1e9\n", "    accel_bias_walk_mps2_sqrt_s: 1e-4\n",
                           "    gyro_bias_walk_deg_s_sqrt_s: 0.0005729577951308233\n",
                           "    saturated_rate_sigma_deg_s: 572.9577951308232\n", "    min_rate_hz: 40\n",
                           "\nsite: ~", "\norigin: ~", "\naiding: ~", "  initial: unknown\n", "  active:",
                           "  hysteresis_s: 5\n", "  classifier: ~"})
    EXPECT_NE(text.find(line), std::string::npos) << line << "\n" << text;
  // Every section and key the loader reads (the reference's structure).
  const ConfigNode printed = ConfigNode::parse(text, "printed.yaml");
  EXPECT_EQ(printed.keys(), (std::vector<std::string>{"version", "input", "pdr", "site", "origin", "aiding", "contexts", "live"}));
  // The same keys, in the same order, as the reference documents (it leaves site, aiding and
  // contexts commented out).
  const ConfigNode reference = ConfigNode::load_file(std::string(PDRNAV_CONFIG_DIR) + "/reference.yaml");
  EXPECT_EQ(printed.child("input").keys(), reference.child("input").keys());
  EXPECT_EQ(printed.child("pdr").keys(), reference.child("pdr").keys());
  for (const char* section : {"alignment", "timing", "detector", "filter"})
    EXPECT_EQ(printed.child("pdr").child(section).keys(), reference.child("pdr").child(section).keys()) << section;
}

TEST(EffectiveConfig, AnglesPrintAsTheDegreesWrittenAndLoadBackExactly) {
  const std::string file = "angles.yaml";
  const RunConfig c = reload(
      "pdr:\n  detector: {sigma_gyro_deg_s: 0.123456789}\n"
      "  filter: {gyro_noise_deg_s: 0.7, zaru_noise_deg_s: 0.013, initial_tilt_sigma_deg: 2.5,\n"
      "           gyro_bias_walk_deg_s_sqrt_s: 3.3e-4, saturated_rate_sigma_deg_s: 1000}\n"
      "  alignment: {initial_heading_deg: -123.25}\n",
      file);
  const std::string text = effective_config_yaml(c);
  for (const char* line : {"sigma_gyro_deg_s: 0.123456789\n", "gyro_noise_deg_s: 0.7\n", "zaru_noise_deg_s: 0.013\n",
                           "initial_tilt_sigma_deg: 2.5\n", "gyro_bias_walk_deg_s_sqrt_s: 0.00033\n",
                           "saturated_rate_sigma_deg_s: 1000\n", "initial_heading_deg: -123.25\n"})
    EXPECT_NE(text.find(line), std::string::npos) << line << "\n" << text;
  expect_same_run_config(c, reload(text, file));
}

TEST(EffectiveConfig, SiteOriginInputAndContextsArePrintedAndLoadBack) {
  const std::string file = "deploy.yaml";
  const RunConfig c = reload(
      "input: {sensor: lord-3dm-gx5-25, skip_bad_rows: yes}\n"
      "site: {lat_deg: 32.9645, lon_deg: -116.5785, alt_m: 1500, date: 2025-10-01}\n"
      "origin: {lat_deg: 46.5197, lon_deg: 6.5668}\n"
      "aiding:\n  instances:\n    a: {type: fixed-offset, params: {offset_deg: 5}}\n"
      "    b: {type: \"null\"}\n"
      "contexts: {initial: cave, active: {cave: [b, a], outdoor: [a]}, hysteresis_s: 2.5, min_dwell_s: 0,\n"
      "           min_confidence: 0.75}\n",
      file);
  const std::string text = effective_config_yaml(c);
  for (const char* line : {"  sensor: lord-3dm-gx5-25\n", "  skip_bad_rows: true\n", "  date: 2025-10-01\n",
                           "  lat_deg: 46.5197\n", "  alt_m: 0\n", "    cave: [b, a]\n", "      type: \"null\"\n",
                           "  initial: cave\n", "  min_confidence: 0.75\n"})
    EXPECT_NE(text.find(line), std::string::npos) << line << "\n" << text;
  expect_same_run_config(c, reload(text, file));
}

TEST(EffectiveConfig, PluginParamsArePrintedAsGivenAndSaidToBeThePlugins) {
  // Keys the host cannot know, nested maps, lists, a quoted YAML null word, a null value, a
  // number written with a trailing zero: all come out as written.
  const std::string file = "params.yaml";
  const RunConfig c = reload(
      "aiding:\n  instances:\n    third:\n      type: fixed-offset\n      params:\n"
      "        offset_deg: 5.0\n        label: \"null\"\n        nothing: ~\n        gains: [1, 2.50, -3]\n"
      "        nested: {deep: {flag: true, word: 'a: b'}}\n        rows: [{x: 1}, {x: 2}]\n"
      "        seed: 9223372036854775807\n",
      file);
  const std::string text = effective_config_yaml(c);
  for (const char* line : {"      params:  # the plugin's own, as given", "        offset_deg: 5.0\n",
                           "        label: \"null\"\n", "        nothing: ~\n", "        gains: [1, 2.50, -3]\n",
                           "            word: \"a: b\"\n", "        seed: 9223372036854775807\n"})
    EXPECT_NE(text.find(line), std::string::npos) << line << "\n" << text;
  expect_same_run_config(c, reload(text, file));
  // In JSON the scalars get the types they read as; the 64-bit seed stays exact.
  const std::string json = effective_config_json(c);
  for (const char* part : {"\"offset_deg\":5,", "\"label\":\"null\"", "\"nothing\":null", "\"gains\":[1,2.5,-3]",
                           "\"deep\":{\"flag\":true,\"word\":\"a: b\"}", "\"seed\":9223372036854775807"})
    EXPECT_NE(json.find(part), std::string::npos) << part << "\n" << json;
}

TEST(EffectiveConfig, DefaultIsolationIsResolvedAsARunResolvesIt) {
  const std::string file = "iso.yaml";
  // Built-in by type: in-process, so no watchdog. An explicit library is not a built-in: a
  // child process with the default watchdog. A type found nowhere: decided by the run.
  const RunConfig c = reload(
      "aiding:\n  instances:\n    builtin: {type: hde}\n"
      "    explicit: {type: hde, library: '" PDRNAV_HDE_PLUGIN_FILE "'}\n"
      "    asked: {type: hde, isolation: process, timeout_ms: 250}\n"
      "    missing: {type: no-such-plugin, optional: true}\n",
      file);
  const std::string text = effective_config_yaml(c);
  const ConfigNode printed = ConfigNode::parse(text, file);
  const ConfigNode instances = printed.child("aiding").child("instances");
  EXPECT_EQ(instances.child("builtin").text("isolation", ""), "in-process");
  EXPECT_FALSE(instances.child("builtin").has("timeout_ms"));
  EXPECT_EQ(instances.child("explicit").text("isolation", ""), "process");
  EXPECT_EQ(instances.child("explicit").integer("timeout_ms", 0), 2000);
  EXPECT_EQ(instances.child("asked").text("isolation", ""), "process");
  EXPECT_EQ(instances.child("asked").integer("timeout_ms", 0), 250);
  EXPECT_FALSE(instances.child("missing").has("isolation"));
  EXPECT_NE(text.find("isolation: in-process  # default for a built-in found by type: "), std::string::npos) << text;
  EXPECT_NE(text.find("isolation not shown: its default depends on the library: no library for plugin type "
                      "'no-such-plugin'"),
            std::string::npos)
      << text;
  expect_same_run_config(c, reload(text, file));
}

TEST(EffectiveConfig, DefinitionsTheLoaderRefusesAreRefusedWithFileAndLine) {
  auto print = [](const std::string& yaml) {
    return config_error([&] { effective_config_yaml(run_config_from(ConfigNode::parse(yaml, "bad.yaml"))); });
  };
  EXPECT_EQ(print("aiding:\n  instances:\n    m:\n      type: hde\n      colour: red\n"),
            "bad.yaml:5: aiding.instances.m.colour: unknown key");
  EXPECT_EQ(print("aiding:\n  plugins: []\n"), "bad.yaml:2: aiding.plugins: unknown key");
  EXPECT_EQ(print("aiding:\n  instances:\n    m:\n      type: hde\n      timeout_ms: 100\n"),
            "bad.yaml:5: aiding.instances.m.timeout_ms: is the watchdog of an isolated instance; this one runs "
            "in-process (isolation: in-process, the default for a built-in)");
  EXPECT_EQ(print("aiding:\n  instances:\n    m: {library: x.so, isolation: sometimes}\n"),
            "bad.yaml:3: aiding.instances.m.isolation: 'sometimes' is not one of: process, in-process");
  EXPECT_EQ(print("contexts:\n  classifier:\n    optional: true\n"),
            "bad.yaml:3: contexts.classifier: needs a type (plugin name) or a library (file)");
  EXPECT_EQ(print("aiding:\n  instances:\n    'bad name': {type: hde}\n"),
            "bad.yaml:3: aiding.instances.bad name: instance names may hold only letters, digits, '_', '-', '.'");
}

TEST(EffectiveConfig, EverySensorProfileLoadsBackTheSame) {
  const RunConfig c = run_config_from(ConfigNode::parse("", "empty.yaml"));
  int profiles = 0;
  for (const auto& e : fs::directory_iterator(std::string(PDRNAV_CONFIG_DIR) + "/sensors")) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    ++profiles;
    const SensorProfile p = SensorProfile::load(e.path().string());
    const std::string text = effective_config_yaml(c, &p, e.path().string());
    // The run configuration is the first document; the profile the second.
    const auto sep = text.find("\n---\n");
    ASSERT_NE(sep, std::string::npos) << text;
    expect_same_run_config(c, reload(text, "empty.yaml"));
    expect_same_sensor_profile(p, SensorProfile::from_config(ConfigNode::parse(text.substr(sep + 5), "p.yaml")));
    const ConfigNode json = ConfigNode::parse(effective_config_json(c, &p, e.path().string()), "p.json");
    EXPECT_EQ(json.text("sensor_profile_file", ""), e.path().string());
    expect_same_sensor_profile(p, SensorProfile::from_config(json.child("sensor_profile")));
  }
  EXPECT_GE(profiles, 3);
}

TEST(EffectiveConfig, ProfilesOutsideTheShippedOnesLoadBackTheSame) {
  // Indices without a header, a rate instead of a time column, deg/s, m/s^2, nT, a tab, a
  // rotation matrix and a bias: the less common spellings.
  const char* profiles[] = {
      "header: false\ndelimiter: tab\ncolumns: {gyro: [3, 4, 5], accel: [0, 1, 2]}\nrate_hz: 200\n"
      "gyro_unit: deg/s\naccel_unit: m/s^2\naxes: [[0, 1, 0], [-1, 0, 0], [0, 0, 1]]\ngyro_bias_deg_s: 0.05\n",
      "name: x\ndelimiter: '|'\ncolumns: {time: t_ms, gyro: [a, b, c], accel: [d, e, f], mag: [g, h, i]}\n"
      "time_unit: ms\ngyro_unit: rad/s\naccel_unit: g\nmag_unit: nT\naxes: [-y, x, z]\ngyro_range_deg_s: 2000\n"
      "accel_range_g: 16\nmount_yaw_deg: -7.5\n",
      "columns: {time: Packet, gyro: [gx, gy, gz], accel: [ax, ay, az]}\ntime_unit: samples\nrate_hz: 400\n"
      "gyro_unit: deg/s\naccel_unit: g\naxes: [x, y, z]\n",
      "columns: {time: 0, gyro: [1, 2, 3], accel: [4, 5, 6], mag: [7, 8, 9]}\nheader: false\ntime_unit: us\n"
      "gyro_unit: rad/s\naccel_unit: g\nmag_unit: mG\naxes: [[0.6, 0.8, 0], [-0.8, 0.6, 0], [0, 0, 1]]\n"};
  const RunConfig c = run_config_from(ConfigNode::parse("", "empty.yaml"));
  for (const char* yaml : profiles) {
    SCOPED_TRACE(yaml);
    const SensorProfile p = SensorProfile::from_config(ConfigNode::parse(yaml, "custom.yaml"));
    const std::string text = effective_config_yaml(c, &p, "custom.yaml");
    const auto sep = text.find("\n---\n");
    ASSERT_NE(sep, std::string::npos) << text;
    expect_same_sensor_profile(p, SensorProfile::from_config(ConfigNode::parse(text.substr(sep + 5), "custom.yaml")));
  }
}

TEST(EffectiveConfig, TheCanonicalCsvHasNoProfileDocument) {
  const RunConfig c = run_config_from(ConfigNode::parse("", "empty.yaml"));
  const SensorProfile canonical = SensorProfile::canonical();
  const std::string text = effective_config_yaml(c, &canonical, "");
  EXPECT_EQ(text.find("\n---\n"), std::string::npos);
  EXPECT_NE(text.find("# Sensor profile: the canonical CSV"), std::string::npos) << text;
  const ConfigNode json = ConfigNode::parse(effective_config_json(c, &canonical, ""), "p.json");
  EXPECT_EQ(json.text("sensor_profile_file", "?"), "");
  EXPECT_EQ(json.child("sensor_profile").text("name", ""), "canonical");
}

}  // namespace
}  // namespace pdrnav
