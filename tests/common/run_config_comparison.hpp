#pragma once
// Field-by-field comparison of two RunConfigs (and sensor profiles), for the round trips of
// `pdrnav config --print`: every number exactly, every plugin definition by what the host
// makes of it (type, library, optional, the isolation and watchdog a run would use, the
// params tree as written).
//
// The structured bindings below list every member of each struct: adding a member makes this
// header fail to compile on purpose, so that the new key is added to the printer
// (framework/src/config/effective_config.cpp) and to this comparison.
#include <gtest/gtest.h>

#include <filesystem>
#include <exception>
#include <optional>
#include <string>

#include "pdrnav/aiding/isolated_plugin_process.hpp"
#include "pdrnav/aiding/plugin_definition.hpp"
#include "pdrnav/aiding/plugin_error.hpp"
#include "pdrnav/config/run_config.hpp"
#include "pdrnav/io/sensor_profile.hpp"

namespace pdrnav::testing {

// How plugin subtrees' scalars must agree: as written (a YAML round trip), or as numbers
// where both are numbers (from JSON, where 5.0 is written 5).
enum class Scalars { as_written, as_numbers };

inline bool same_number(const std::string& a, const std::string& b) {
  try {
    std::size_t ua = 0, ub = 0;
    const double x = std::stod(a, &ua), y = std::stod(b, &ub);
    return ua == a.size() && ub == b.size() && x == y;
  } catch (const std::exception&) {
    return false;
  }
}

// Two YAML subtrees alike as ConfigNode reads them: same keys in the same order, same scalar
// texts, nulls in the same places.
inline void expect_same_tree(const ConfigNode& a, const ConfigNode& b, const std::string& where,
                             Scalars scalars = Scalars::as_written) {
  ASSERT_EQ(a.is_map(), b.is_map()) << where;
  ASSERT_EQ(a.is_sequence(), b.is_sequence()) << where;
  ASSERT_EQ(a.is_null(), b.is_null()) << where;
  if (a.is_map()) {
    ASSERT_EQ(a.keys(), b.keys()) << where;
    for (const auto& k : a.keys()) {
      ASSERT_EQ(a.has(k), b.has(k)) << where << "." << k;
      if (a.has(k)) expect_same_tree(a.child(k), b.child(k), where + "." + k, scalars);
    }
  } else if (a.is_sequence()) {
    ASSERT_EQ(a.size(), b.size()) << where;
    for (std::size_t i = 0; i < a.size(); ++i)
      expect_same_tree(a.element(i), b.element(i), where + "[" + std::to_string(i) + "]", scalars);
  } else if (!a.is_null()) {
    if (scalars == Scalars::as_numbers && same_number(a.as_text(), b.as_text())) return;
    EXPECT_EQ(a.as_text(), b.as_text()) << where;
  }
}

// What a run makes of a definition: its isolation (nullopt: the library is not found now).
inline std::optional<bool> isolation_of(const PluginDefinition& d, const std::optional<ConfigNode>& aiding,
                                        const std::filesystem::path& base, std::uint32_t kind) {
  try {
    return runs_isolated(d, plugin_registry_for(aiding, base), base, kind);
  } catch (const PluginError&) {
    return std::nullopt;
  }
}

inline void expect_same_definition(const PluginDefinition& a, const std::optional<ConfigNode>& aiding_a,
                                   const std::string& source_a, const PluginDefinition& b,
                                   const std::optional<ConfigNode>& aiding_b, const std::string& source_b,
                                   std::uint32_t kind, const std::string& where, Scalars scalars) {
  EXPECT_EQ(a.type, b.type) << where;
  EXPECT_EQ(a.library, b.library) << where;
  EXPECT_EQ(a.optional, b.optional) << where;
  const auto ia = isolation_of(a, aiding_a, std::filesystem::path(source_a).parent_path(), kind);
  const auto ib = isolation_of(b, aiding_b, std::filesystem::path(source_b).parent_path(), kind);
  if (ia && ib) {
    EXPECT_EQ(*ia, *ib) << where << ": isolation";
    if (*ia) {
      EXPECT_EQ(a.timeout.value_or(IsolatedPluginProcess::kDefaultTimeout),
                b.timeout.value_or(IsolatedPluginProcess::kDefaultTimeout))
          << where << ": timeout_ms";
    }
  } else {
    EXPECT_EQ(ia.has_value(), ib.has_value()) << where << ": the library is found for one only";
    EXPECT_EQ(a.isolation, b.isolation) << where;
    EXPECT_EQ(a.timeout, b.timeout) << where;
  }
  ASSERT_EQ(a.params.has_value(), b.params.has_value()) << where << ".params";
  if (a.params) expect_same_tree(*a.params, *b.params, where + ".params", scalars);
}

// `a` is the original, `b` the one loaded back (its source may differ: it is not compared).
inline void expect_same_run_config(const RunConfig& a, const RunConfig& b, Scalars scalars = Scalars::as_written) {
  [[maybe_unused]] const auto& [source, sensor_profile, skip_bad_rows, pdr, site, origin, aiding, contexts,
                                classifier, live] = a;
  [[maybe_unused]] const auto& [live_walkers, live_status_period, live_silent_after, live_map_overlay] = a.live;
  ASSERT_EQ(a.live.map_overlay.has_value(), b.live.map_overlay.has_value());
  if (a.live.map_overlay) {
    EXPECT_EQ(a.live.map_overlay->image, b.live.map_overlay->image);
    EXPECT_EQ(a.live.map_overlay->south_west.lat_deg, b.live.map_overlay->south_west.lat_deg);
    EXPECT_EQ(a.live.map_overlay->south_west.lon_deg, b.live.map_overlay->south_west.lon_deg);
    EXPECT_EQ(a.live.map_overlay->north_east.lat_deg, b.live.map_overlay->north_east.lat_deg);
    EXPECT_EQ(a.live.map_overlay->north_east.lon_deg, b.live.map_overlay->north_east.lon_deg);
  }
  EXPECT_EQ(a.live.status_period_s, b.live.status_period_s);
  EXPECT_EQ(a.live.silent_after_s, b.live.silent_after_s);
  ASSERT_EQ(a.live.walkers.size(), b.live.walkers.size());
  for (std::size_t i = 0; i < a.live.walkers.size(); ++i) {
    EXPECT_EQ(a.live.walkers[i].name, b.live.walkers[i].name);
    EXPECT_EQ(a.live.walkers[i].sensor, b.live.walkers[i].sensor);
  }
  EXPECT_EQ(a.sensor_profile, b.sensor_profile);
  EXPECT_EQ(a.skip_bad_rows, b.skip_bad_rows);

  [[maybe_unused]] const auto& [alignment, timing, detector, filter] = a.pdr;
  [[maybe_unused]] const auto& [al1, al2, al3, al4] = a.pdr.alignment;
  const AlignmentParameters &aa = a.pdr.alignment, &ba = b.pdr.alignment;
  EXPECT_EQ(aa.duration_s, ba.duration_s);
  EXPECT_EQ(aa.min_stance_s, ba.min_stance_s);
  EXPECT_EQ(aa.max_accel_dev_mps2, ba.max_accel_dev_mps2);
  EXPECT_EQ(aa.initial_heading_deg, ba.initial_heading_deg);

  [[maybe_unused]] const auto& [t1, t2, t3, t4, t5, t6, t7] = a.pdr.timing;
  const TimingParameters &at = a.pdr.timing, &bt = b.pdr.timing;
  EXPECT_EQ(at.max_gap_s, bt.max_gap_s);
  EXPECT_EQ(at.max_step_s, bt.max_step_s);
  EXPECT_EQ(at.min_dt_fraction, bt.min_dt_fraction);
  EXPECT_EQ(at.clock_jump_s, bt.clock_jump_s);
  EXPECT_EQ(at.min_rate_hz, bt.min_rate_hz);
  EXPECT_EQ(at.max_bridge_s, bt.max_bridge_s);
  EXPECT_NEAR(at.bridge_heading_sigma_rad_s, bt.bridge_heading_sigma_rad_s, 1e-12);

  [[maybe_unused]] const auto& [d1, d2, d3, d4, d5, d6, d7, d8, d9, d10, d11, d12, d13] = a.pdr.detector;
  const DetectorParameters &ad = a.pdr.detector, &bd = b.pdr.detector;
  EXPECT_EQ(ad.window_s, bd.window_s);
  EXPECT_EQ(ad.sigma_accel_mps2, bd.sigma_accel_mps2);
  EXPECT_EQ(ad.sigma_gyro_rad_s, bd.sigma_gyro_rad_s);
  EXPECT_EQ(ad.threshold, bd.threshold);
  EXPECT_EQ(ad.adaptive, bd.adaptive);
  EXPECT_EQ(ad.adaptive_max_threshold, bd.adaptive_max_threshold);
  EXPECT_EQ(ad.adaptive_fraction, bd.adaptive_fraction);
  EXPECT_EQ(ad.adaptive_horizon_s, bd.adaptive_horizon_s);
  EXPECT_EQ(ad.min_stance_s, bd.min_stance_s);
  EXPECT_EQ(ad.velocity_gate_chi2, bd.velocity_gate_chi2);
  EXPECT_EQ(ad.velocity_gate_max_s, bd.velocity_gate_max_s);
  EXPECT_EQ(ad.stance_motion_window_s, bd.stance_motion_window_s);
  EXPECT_EQ(ad.stance_max_velocity_mps, bd.stance_max_velocity_mps);

  [[maybe_unused]] const auto& [f1, f2, f3, f4, f5, f6, f7, f8, f9, f10, f11, f12, f13, f14, f15, f16, f17, f18,
                                f19, f20, f21, f22] = a.pdr.filter;
  const FilterParameters &af = a.pdr.filter, &bf = b.pdr.filter;
  EXPECT_EQ(af.gravity_mps2, bf.gravity_mps2);
  EXPECT_EQ(af.accel_noise_mps2, bf.accel_noise_mps2);
  EXPECT_EQ(af.gyro_noise_rad_s, bf.gyro_noise_rad_s);
  EXPECT_EQ(af.accel_bias_walk_mps2_sqrt_s, bf.accel_bias_walk_mps2_sqrt_s);
  EXPECT_EQ(af.gyro_bias_walk_rad_s_sqrt_s, bf.gyro_bias_walk_rad_s_sqrt_s);
  EXPECT_EQ(af.zupt_noise_mps, bf.zupt_noise_mps);
  EXPECT_EQ(af.rolling_height_m, bf.rolling_height_m);
  EXPECT_EQ(af.rolling_height_sigma_m, bf.rolling_height_sigma_m);
  EXPECT_EQ(af.rolling_height_walk_m_sqrt_s, bf.rolling_height_walk_m_sqrt_s);
  EXPECT_EQ(af.zupt_lever_arm_m, bf.zupt_lever_arm_m);
  EXPECT_EQ(af.zaru, bf.zaru);
  EXPECT_EQ(af.zaru_min_stance_s, bf.zaru_min_stance_s);
  EXPECT_EQ(af.zaru_block_s, bf.zaru_block_s);
  EXPECT_EQ(af.zaru_noise_rad_s, bf.zaru_noise_rad_s);
  EXPECT_EQ(af.gyro_saturation_rad_s, bf.gyro_saturation_rad_s);  // not a config key: stays the default
  EXPECT_EQ(af.saturated_rate_sigma_rad_s, bf.saturated_rate_sigma_rad_s);
  EXPECT_EQ(af.accel_saturation_mps2, bf.accel_saturation_mps2);  // not a config key either
  EXPECT_EQ(af.saturated_accel_sigma_mps2, bf.saturated_accel_sigma_mps2);
  EXPECT_EQ(af.initial_tilt_sigma_rad, bf.initial_tilt_sigma_rad);
  EXPECT_EQ(af.initial_heading_sigma_rad, bf.initial_heading_sigma_rad);
  EXPECT_EQ(af.initial_accel_bias_sigma_mps2, bf.initial_accel_bias_sigma_mps2);
  EXPECT_EQ(af.initial_gyro_bias_sigma_rad_s, bf.initial_gyro_bias_sigma_rad_s);

  ASSERT_EQ(a.site.has_value(), b.site.has_value()) << "site";
  if (a.site) {
    [[maybe_unused]] const auto& [s1, s2, s3, s4] = *a.site;
    EXPECT_EQ(a.site->latitude_deg, b.site->latitude_deg);
    EXPECT_EQ(a.site->longitude_deg, b.site->longitude_deg);
    EXPECT_EQ(a.site->altitude_m, b.site->altitude_m);
    EXPECT_EQ(a.site->date, b.site->date);
  }
  ASSERT_EQ(a.origin.has_value(), b.origin.has_value()) << "origin";
  if (a.origin) {
    [[maybe_unused]] const auto& [o1, o2, o3] = *a.origin;
    EXPECT_EQ(a.origin->lat_deg, b.origin->lat_deg);
    EXPECT_EQ(a.origin->lon_deg, b.origin->lon_deg);
    EXPECT_EQ(a.origin->alt_m, b.origin->alt_m);
  }

  ASSERT_EQ(a.aiding.has_value(), b.aiding.has_value()) << "aiding";
  if (a.aiding) {
    EXPECT_EQ(a.aiding->texts("plugin_path"), b.aiding->texts("plugin_path"));
    const auto ia = a.aiding->find_child("instances"), ib = b.aiding->find_child("instances");
    ASSERT_EQ(ia.has_value(), ib.has_value()) << "aiding.instances";
    if (ia) {
      ASSERT_EQ(ia->keys(), ib->keys()) << "aiding.instances";
      for (const auto& name : ia->keys())
        expect_same_definition(read_heading_aid_definition(*ia, name), a.aiding, a.source,
                               read_heading_aid_definition(*ib, name), b.aiding, b.source, PDRNAV_KIND_HEADING_AID,
                               "aiding.instances." + name, scalars);
    }
  }

  [[maybe_unused]] const auto& [c1, c2, c3, c4, c5] = a.contexts;
  EXPECT_EQ(a.contexts.initial, b.contexts.initial);
  EXPECT_EQ(a.contexts.active, b.contexts.active);
  EXPECT_EQ(a.contexts.hysteresis_s, b.contexts.hysteresis_s);
  EXPECT_EQ(a.contexts.min_dwell_s, b.contexts.min_dwell_s);
  EXPECT_EQ(a.contexts.min_confidence, b.contexts.min_confidence);

  ASSERT_EQ(a.classifier.has_value(), b.classifier.has_value()) << "contexts.classifier";
  if (a.classifier)
    expect_same_definition(read_plugin_definition(*a.classifier), a.aiding, a.source,
                           read_plugin_definition(*b.classifier), b.aiding, b.source,
                           PDRNAV_KIND_CONTEXT_CLASSIFIER, "contexts.classifier", scalars);
}

inline void expect_same_column(const SensorProfile::Column& a, const SensorProfile::Column& b, const std::string& where) {
  EXPECT_EQ(a.name, b.name) << where;
  EXPECT_EQ(a.index, b.index) << where;
}

inline void expect_same_sensor_profile(const SensorProfile& a, const SensorProfile& b) {
  [[maybe_unused]] const auto& [name, has_header, delimiter, time, time_to_s, time_is_sample_index, rate_hz, gyro,
                                accel, mag, mag_optional, gyro_to_rad_s, accel_to_m_s2, mag_to_uT, gyro_range_rad_s,
                                accel_range_mps2, gyro_bias_rad_s, axes_to_flu, mount_yaw_rad] = a;
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.has_header, b.has_header);
  EXPECT_EQ(a.delimiter, b.delimiter);
  ASSERT_EQ(a.time.has_value(), b.time.has_value()) << "columns.time";
  if (a.time) expect_same_column(*a.time, *b.time, "columns.time");
  EXPECT_EQ(a.time_to_s, b.time_to_s);
  EXPECT_EQ(a.time_is_sample_index, b.time_is_sample_index);
  EXPECT_EQ(a.rate_hz, b.rate_hz);
  for (int i = 0; i < 3; ++i) {
    expect_same_column(a.gyro[i], b.gyro[i], "columns.gyro");
    expect_same_column(a.accel[i], b.accel[i], "columns.accel");
  }
  ASSERT_EQ(a.mag.has_value(), b.mag.has_value()) << "columns.mag";
  if (a.mag)
    for (std::size_t i = 0; i < 3; ++i) expect_same_column((*a.mag)[i], (*b.mag)[i], "columns.mag");
  EXPECT_EQ(a.mag_optional, b.mag_optional);
  EXPECT_EQ(a.gyro_to_rad_s, b.gyro_to_rad_s);
  EXPECT_EQ(a.accel_to_m_s2, b.accel_to_m_s2);
  EXPECT_EQ(a.mag_to_uT, b.mag_to_uT);
  EXPECT_EQ(a.gyro_range_rad_s, b.gyro_range_rad_s);
  EXPECT_EQ(a.accel_range_mps2, b.accel_range_mps2);
  EXPECT_EQ(a.gyro_bias_rad_s, b.gyro_bias_rad_s);
  EXPECT_EQ(a.axes_to_flu, b.axes_to_flu);
  EXPECT_EQ(a.mount_yaw_rad, b.mount_yaw_rad);
}

}  // namespace pdrnav::testing
