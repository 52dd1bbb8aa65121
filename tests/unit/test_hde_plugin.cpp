// The "hde" plugin as the host sees it (plugins/hde/src/hde_plugin.cpp): the built library
// opened with dlopen and driven through the C ABI with a minimal host table. Bad params are
// refused naming the key; every param is read in create; footfalls come back as
// HEADING_CORRECTION once the grid is known, with the status and values of the module.
#include <gtest/gtest.h>

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "pdrnav/sdk/plugin_abi.h"

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct FakeHost {
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> texts;
  std::map<std::string, bool> booleans;
  std::set<std::string> asked;
  std::vector<std::string> errors;
  std::string status;
  std::vector<std::string> warnings;
  double t = std::nan("");
  // What aid_output answers (ABI 1.5): instance name -> its output at this footfall.
  std::map<std::string, pdrnav_heading_output> spoken;
};

FakeHost& host_of(void* ctx) { return *static_cast<FakeHost*>(ctx); }

void log_fn(void* ctx, int32_t level, const char* m) {
  if (level == PDRNAV_LOG_ERROR) host_of(ctx).errors.emplace_back(m);
  if (level == PDRNAV_LOG_WARNING) host_of(ctx).warnings.emplace_back(m);
}
int32_t aid_output_fn(void* ctx, const char* instance, pdrnav_heading_output* out) {
  FakeHost& h = host_of(ctx);
  auto it = h.spoken.find(instance);
  if (it == h.spoken.end()) return PDRNAV_CONFIG_ABSENT;
  const uint32_t size = out->struct_size;
  std::memcpy(out, &it->second, std::min<std::size_t>(size, sizeof *out));
  out->struct_size = size;
  return PDRNAV_CONFIG_FOUND;
}
int32_t number_fn(void* ctx, const char* key, double* v) {
  FakeHost& h = host_of(ctx);
  h.asked.insert(key);
  if (h.texts.count(key)) return PDRNAV_CONFIG_WRONG_TYPE;
  auto it = h.numbers.find(key);
  if (it == h.numbers.end()) return PDRNAV_CONFIG_ABSENT;
  *v = it->second;
  return PDRNAV_CONFIG_FOUND;
}
int32_t text_fn(void* ctx, const char* key, const char** v) {
  FakeHost& h = host_of(ctx);
  h.asked.insert(key);
  auto it = h.texts.find(key);
  if (it == h.texts.end()) return PDRNAV_CONFIG_ABSENT;
  *v = it->second.c_str();
  return PDRNAV_CONFIG_FOUND;
}
int32_t boolean_fn(void* ctx, const char* key, int32_t* v) {
  FakeHost& h = host_of(ctx);
  h.asked.insert(key);
  auto it = h.booleans.find(key);
  if (it == h.booleans.end()) return PDRNAV_CONFIG_ABSENT;
  *v = it->second ? 1 : 0;
  return PDRNAV_CONFIG_FOUND;
}
double time_fn(void* ctx) { return host_of(ctx).t; }
void status_fn(void* ctx, uint32_t, const char* s) { host_of(ctx).status = s; }
int32_t site_fn(void*, pdrnav_site_field*) { return PDRNAV_CONFIG_ABSENT; }
int32_t path_fn(void* ctx, const char* key, const char** v) { return text_fn(ctx, key, v); }

class HdePluginTest : public ::testing::Test {
 protected:
  void SetUp() override {
    lib_ = dlopen(PDRNAV_HDE_PLUGIN_FILE, RTLD_NOW | RTLD_LOCAL);
    ASSERT_NE(lib_, nullptr) << dlerror();
    auto entry = reinterpret_cast<pdrnav_plugin_entry_fn>(dlsym(lib_, PDRNAV_PLUGIN_ENTRY_NAME));
    ASSERT_NE(entry, nullptr);
    d_ = entry();
    ASSERT_NE(d_, nullptr);
  }
  void TearDown() override {
    if (lib_) dlclose(lib_);
  }
  pdrnav_instance* create() {
    s_ = pdrnav_host_services{};
    s_.struct_size = sizeof s_;
    s_.abi_major = PDRNAV_ABI_MAJOR;
    s_.abi_minor = PDRNAV_ABI_MINOR;
    s_.host_context = &host_;
    s_.instance_name = "hde";
    s_.log = log_fn;
    s_.config_number = number_fn;
    s_.config_text = text_fn;
    s_.config_boolean = boolean_fn;
    s_.data_time = time_fn;
    s_.report_status = status_fn;
    s_.site_field = site_fn;
    s_.config_path = path_fn;
    s_.aid_output = aid_output_fn;
    return d_->create(&s_);
  }
  std::string create_error() {
    pdrnav_instance* i = create();
    if (i) {
      d_->destroy(i);
      return "";
    }
    return host_.errors.empty() ? "(no message)" : host_.errors.back();
  }

  void* lib_ = nullptr;
  const pdrnav_plugin_descriptor* d_ = nullptr;
  FakeHost host_;
  pdrnav_host_services s_{};
};

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << "in: " << (text)

// Another instance's output with these values, for aid_output.
pdrnav_heading_output output_saying(std::initializer_list<std::pair<const char*, double>> values) {
  pdrnav_heading_output o{};
  o.struct_size = sizeof o;
  for (const auto& [name, value] : values) {
    std::strcpy(o.values[o.value_count].name, name);
    o.values[o.value_count++].value = value;
  }
  return o;
}

// An output's named values.
std::map<std::string, double> values_of(const pdrnav_heading_output& o) {
  std::map<std::string, double> v;
  for (uint32_t i = 0; i < o.value_count; ++i) v[o.values[i].name] = o.values[i].value;
  return v;
}

// A footfall at a PDR and fused heading of 30 deg, one 1.3-m stride north after the last.
pdrnav_footfall footfall_at_30_deg() {
  pdrnav_footfall f{};
  f.struct_size = sizeof f;
  f.attitude_wxyz[0] = 1.0;
  f.heading_rad = 30.0 * kDeg;
  f.heading_variance = f.fused_heading_variance_rad2 = 1e-4;
  f.fused_heading_rad = 30.0 * kDeg;
  f.dt_since_last = 1.1;
  f.step[1] = 1.3;
  return f;
}

}  // namespace

TEST_F(HdePluginTest, DescriptorNamesTheTypeAndItsContexts) {
  EXPECT_STREQ(d_->name, "hde");
  EXPECT_STREQ(d_->version, "1.0.0");
  EXPECT_STREQ(d_->license, "MIT");
  ASSERT_NE(d_->contexts, nullptr);
  EXPECT_STREQ(d_->contexts[0], "indoor");
  EXPECT_STREQ(d_->contexts[1], "tunnel");
  EXPECT_EQ(d_->contexts[2], nullptr);
}

TEST_F(HdePluginTest, BadParamsAreRefusedNamingTheKey) {
  host_.numbers = {{"grid_deg", 60}};
  EXPECT_HAS(create_error(), "params.grid_deg: must be 90 or 45");
  host_ = FakeHost{};
  host_.texts = {{"mode", "zigzag"}};
  EXPECT_HAS(create_error(), "params.mode: must be grid or straight-path");
  host_ = FakeHost{};
  host_.numbers = {{"max_leg_error_deg", 30}};  // more than a quarter of the grid
  EXPECT_HAS(create_error(), "params.max_leg_error_deg: ");
  host_ = FakeHost{};
  host_.numbers = {{"window_strides", 4.5}};
  EXPECT_HAS(create_error(), "params.window_strides: expected a whole number");
  host_ = FakeHost{};
  host_.texts = {{"stride_sigma_deg", "two"}};
  EXPECT_HAS(create_error(), "params.stride_sigma_deg: expected a number");
  host_ = FakeHost{};
  host_.texts = {{"magnetometer", "mag"}};  // grid mode
  EXPECT_HAS(create_error(), "params.magnetometer: only in mode straight-path");
  host_ = FakeHost{};
  host_.texts = {{"mode", "straight-path"}, {"magnetometer", "mag"}};
  host_.numbers = {{"mag_sigma_deg", 0.1}};
  EXPECT_HAS(create_error(), "params.mag_sigma_deg: ");
  host_ = FakeHost{};
  host_.numbers = {{"grid_deg", 45}, {"max_leg_error_deg", 11}};
  EXPECT_EQ(create_error(), "");
}

TEST_F(HdePluginTest, EveryParamIsReadInCreate) {
  ASSERT_EQ(create_error(), "");
  for (const char* key : {"mode", "grid_deg", "building_heading_deg", "max_leg_error_deg", "window_strides",
                          "spread_deg", "min_stride_m", "max_stride_interval_s", "stride_sigma_deg", "path_sigma_deg",
                          "gate_sigmas", "max_refusals", "resume_legs", "learn_legs", "first_leg_m", "learn_in_shadow",
                          "curvature_window_m", "curvature_sigmas", "drift_prior_deg_h", "drift_walk_deg_h_sqrt_s",
                          "turn_noise_pct", "heading_noise_deg2_s", "follow_pdr_bias", "rest_drift_update", "magnetometer",
                          "mag_sigma_deg", "mag_sigma_measured", "mag_offset_walk_deg_sqrt_m", "run_from_last_fix", "drift_from"})
    EXPECT_TRUE(host_.asked.count(key)) << key;
}

TEST_F(HdePluginTest, FootfallsBecomeHeadingCorrectionsOnceTheGridIsKnown) {
  pdrnav_instance* inst = create();
  ASSERT_NE(inst, nullptr);
  ASSERT_EQ(d_->set_active(inst, 1), PDRNAV_OK);
  pdrnav_footfall f{};
  f.struct_size = sizeof f;
  f.attitude_wxyz[0] = 1.0;
  f.heading_variance = 1e-4;
  f.fused_heading_variance_rad2 = 1e-4;
  // 20 m north, a corner, 20 m east: two legs at right angles make the grid.
  std::vector<double> dirs(15, 0.0);
  dirs.push_back(45.0 * kDeg);
  dirs.insert(dirs.end(), 15, 90.0 * kDeg);
  pdrnav_heading_output out{};
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    f.index = i;
    f.t = 1.1 * static_cast<double>(i + 1);
    f.dt_since_last = 1.1;
    f.step[0] = 1.3 * std::sin(dirs[i]);
    f.step[1] = 1.3 * std::cos(dirs[i]);
    f.heading_rad = dirs[i];
    f.fused_heading_rad = dirs[i];
    host_.t = f.t;
    out = pdrnav_heading_output{};
    out.struct_size = sizeof out;
    ASSERT_EQ(d_->on_footfall(inst, &f, nullptr, &out), PDRNAV_OK);
    if (i < 10) {
      EXPECT_EQ(out.kind, PDRNAV_OUTPUT_NONE);
      EXPECT_TRUE(out.flags & PDRNAV_FLAG_NOT_READY);
      EXPECT_HAS(std::string(out.status), "learning the building grid");
    }
  }
  EXPECT_EQ(out.kind, PDRNAV_OUTPUT_HEADING_CORRECTION);
  EXPECT_NEAR(out.heading_rad, 0.0, 0.5 * kDeg);
  EXPECT_GT(out.variance_rad2, 0.0);
  EXPECT_EQ(host_.status, std::string(out.status));
  std::map<std::string, double> values = values_of(out);
  for (const char* name : {"state", "correction_deg", "sigma_deg", "drift_deg_h", "building_deg", "dominant_deg",
                           "leg_error_deg", "snaps", "refused"})
    EXPECT_TRUE(values.count(name)) << name;
  EXPECT_NEAR(values["dominant_deg"], 90.0, 1e-6);
  EXPECT_EQ(values["state"], 3.0);  // snapping
  EXPECT_GE(values["snaps"], 1.0);
  d_->destroy(inst);
}

// ABI 1.4: after a rest, the PDR's vertical-bias variance (u' P u, u the body's up; here the
// foot is level, so P's z-z) becomes HDE's drift sigma when no stride had measured the drift.
// A footfall from a 1.3 host stops before gyro_bias_covariance: nothing is read, nothing
// changes.
TEST_F(HdePluginTest, ARestTakesThePdrsBiasVarianceFromAnAbi14Footfall) {
  auto drift_sigma_after_rest = [&](std::uint32_t footfall_size) {
    pdrnav_instance* inst = create();
    EXPECT_NE(inst, nullptr);
    if (!inst) return std::nan("");
    EXPECT_EQ(d_->set_active(inst, 1), PDRNAV_OK);
    pdrnav_footfall f{};
    f.struct_size = footfall_size;
    f.attitude_wxyz[0] = 1.0;
    f.heading_variance = 1e-4;
    f.fused_heading_variance_rad2 = 1e-4;
    const double sigma = 5.0 * kDeg / 3600.0;  // 5 deg/h
    f.gyro_bias_covariance[0] = f.gyro_bias_covariance[4] = 1e-6;
    f.gyro_bias_covariance[8] = sigma * sigma;
    pdrnav_heading_output out{};
    for (int i = 0; i < 3; ++i) {
      f.index = static_cast<std::uint64_t>(i);
      f.t = 1.1 * (i + 1) + (i == 2 ? 20.0 : 0.0);
      f.dt_since_last = i == 2 ? 21.1 : 1.1;
      f.step[1] = i == 2 ? 0.0 : 1.3;
      f.rest_position_correction[1] = i == 2 ? 0.02 : 0.0;  // the walker stood: a rest update
      host_.t = f.t;
      out = pdrnav_heading_output{};
      out.struct_size = sizeof out;
      EXPECT_EQ(d_->on_footfall(inst, &f, nullptr, &out), PDRNAV_OK);
    }
    const auto values = values_of(out);
    const double value = values.count("drift_sigma_deg_h") ? values.at("drift_sigma_deg_h") : std::nan("");
    d_->destroy(inst);
    return value;
  };
  const double v14 = drift_sigma_after_rest(sizeof(pdrnav_footfall));
  const double v13 = drift_sigma_after_rest(static_cast<std::uint32_t>(offsetof(pdrnav_footfall, gyro_bias_covariance)));
  EXPECT_NEAR(v14, 5.0, 0.1);
  EXPECT_GT(v13, 50.0);  // the prior (drift_prior_deg_h), grown a little
}

// ABI 1.5: straight-path mode with params.magnetometer reads that instance's heading through
// aid_output: a calibrated one starts the offset (mag_heading_deg - the PDR heading), an
// uncalibrated one (CALIBRATING) is not used, and an instance that never speaks is warned
// about once.
TEST_F(HdePluginTest, StraightPathHearsTheNamedMagnetometer) {
  auto offset_after = [&](bool speaks, uint32_t flags) {
    host_ = FakeHost{};
    host_.texts = {{"mode", "straight-path"}, {"magnetometer", "mag"}};
    pdrnav_instance* inst = create();
    EXPECT_NE(inst, nullptr);
    if (!inst) return std::nan("");
    EXPECT_EQ(d_->set_active(inst, 1), PDRNAV_OK);
    pdrnav_heading_output mag = output_saying({{"mag_heading_deg", 37.0}, {"calibrations", 1.0}});
    mag.flags = flags;
    if (speaks) host_.spoken["mag"] = mag;
    pdrnav_footfall f = footfall_at_30_deg();
    pdrnav_heading_output out{};
    for (int i = 0; i < 3; ++i) {
      f.index = static_cast<std::uint64_t>(i);
      f.t = 1.1 * (i + 1);
      out = pdrnav_heading_output{};
      out.struct_size = sizeof out;
      EXPECT_EQ(d_->on_footfall(inst, &f, nullptr, &out), PDRNAV_OK);
    }
    const auto values = values_of(out);
    const double value = values.count("mag_offset_deg") ? values.at("mag_offset_deg") : -999.0;
    d_->destroy(inst);
    return value;
  };
  EXPECT_NEAR(offset_after(true, PDRNAV_FLAG_DISTURBED), 7.0, 1e-6);  // disturbed is the point
  EXPECT_TRUE(host_.warnings.empty());
  EXPECT_TRUE(std::isnan(offset_after(true, PDRNAV_FLAG_CALIBRATING)));
  EXPECT_TRUE(std::isnan(offset_after(false, 0)));
  ASSERT_EQ(host_.warnings.size(), 1u);
  EXPECT_HAS(host_.warnings[0], "params.magnetometer: instance 'mag' has not spoken before this one");
}

// In shadow, straight-path mode measures the readings the magnetometer flags DISTURBED along
// a straight run (the weight and the offset), and an activation within that disturbance starts
// from them: the first active footfall's offset is the run's (7 deg), not that footfall's own
// reading (15 deg), and the weight is measured, not the 40-deg prior. Clean readings are not
// the structure's and are not measured.
TEST_F(HdePluginTest, StraightPathMeasuresTheDisturbanceInShadow) {
  auto first_active = [&](uint32_t flags) {
    host_ = FakeHost{};
    host_.texts = {{"mode", "straight-path"}, {"magnetometer", "mag"}};
    pdrnav_instance* inst = create();
    EXPECT_NE(inst, nullptr);
    if (!inst) return std::map<std::string, double>{};
    EXPECT_EQ(d_->set_active(inst, 0), PDRNAV_OK);
    pdrnav_footfall f = footfall_at_30_deg();
    pdrnav_heading_output out{};
    const int shadowed = 150;  // 195 m of straight: the estimate needs 96 readings
    for (int i = 0; i <= shadowed; ++i) {
      if (i == shadowed) {
        EXPECT_EQ(d_->set_active(inst, 1), PDRNAV_OK);
      }
      // The rails' pattern, +-8 deg over 25 strides, about an offset of 7 deg; the activation's
      // reading at its crest.
      const double pattern = i == shadowed ? 8.0 : 8.0 * std::sin(2.0 * std::numbers::pi * i / 25.0);
      pdrnav_heading_output mag = output_saying({{"mag_heading_deg", 37.0 + pattern}, {"calibrations", 1.0}});
      mag.flags = flags;
      host_.spoken["mag"] = mag;
      f.index = static_cast<std::uint64_t>(i);
      f.t = 1.1 * (i + 1);
      out = pdrnav_heading_output{};
      out.struct_size = sizeof out;
      EXPECT_EQ(d_->on_footfall(inst, &f, nullptr, &out), PDRNAV_OK);
    }
    auto values = values_of(out);
    d_->destroy(inst);
    return values;
  };
  const auto disturbed = first_active(PDRNAV_FLAG_DISTURBED);
  ASSERT_TRUE(disturbed.count("mag_offset_deg") && disturbed.count("mag_sigma_deg"));
  EXPECT_NEAR(disturbed.at("mag_offset_deg"), 7.0, 1.0);
  EXPECT_LT(disturbed.at("mag_sigma_deg"), 20.0);
  const auto clean = first_active(0);
  ASSERT_TRUE(clean.count("mag_offset_deg") && clean.count("mag_sigma_deg"));
  EXPECT_NEAR(clean.at("mag_offset_deg"), 15.0, 1e-6);
  EXPECT_NEAR(clean.at("mag_sigma_deg"), 40.0, 1e-6);
}

// params.drift_from: in shadow, the drift of the first named instance that steers (its
// output is not none) and says drift_deg_h and drift_sigma_deg_h is taken over with the
// heading; one that has stopped steering is not heard, and a name that never speaks is warned
// about once.
TEST_F(HdePluginTest, ShadowHearsTheDriftOfTheInstanceThatSteers) {
  host_ = FakeHost{};
  host_.texts = {{"mode", "straight-path"}, {"drift_from", "mag, hde"}};
  pdrnav_instance* inst = create();
  ASSERT_NE(inst, nullptr);
  EXPECT_EQ(d_->set_active(inst, 0), PDRNAV_OK);
  pdrnav_heading_output grid = output_saying({{"drift_deg_h", -140.0}, {"drift_sigma_deg_h", 12.0}});
  grid.kind = PDRNAV_OUTPUT_HEADING_CORRECTION;
  grid.heading_rad = 0.1;
  grid.variance_rad2 = 1e-4;
  host_.spoken["hde"] = grid;
  pdrnav_footfall f = footfall_at_30_deg();
  auto step = [&](int i) {
    f.index = static_cast<std::uint64_t>(i);
    f.t = 1.1 * (i + 1);
    pdrnav_heading_output out{};
    out.struct_size = sizeof out;
    EXPECT_EQ(d_->on_footfall(inst, &f, nullptr, &out), PDRNAV_OK);
    return values_of(out);
  };
  for (int i = 0; i < 3; ++i) {
    const auto v = step(i);
    EXPECT_NEAR(v.at("drift_deg_h"), -140.0, 1e-9);
    EXPECT_NEAR(v.at("drift_sigma_deg_h"), 12.0, 0.01);
  }
  ASSERT_EQ(host_.warnings.size(), 1u);
  EXPECT_HAS(host_.warnings[0], "params.drift_from: instance 'mag' has not spoken before this one");
  // The grid instance hands over (its output is none from now on): its last drift stays, and
  // grows uncertain by the drift's random walk.
  host_.spoken["hde"].kind = PDRNAV_OUTPUT_NONE;
  host_.spoken["hde"].values[0].value = 500.0;
  const auto v = step(3);
  EXPECT_NEAR(v.at("drift_deg_h"), -140.0, 1e-9);
  EXPECT_GT(v.at("drift_sigma_deg_h"), 12.0);
  EXPECT_EQ(host_.warnings.size(), 1u);
  d_->destroy(inst);
}
