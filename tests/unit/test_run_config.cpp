// The reference configuration documents every key with its default: loading it must give
// exactly the built-in defaults, so the document cannot drift from the code.
#include <gtest/gtest.h>

#include "pdrnav/common/error.hpp"
#include "pdrnav/config/run_config.hpp"

namespace pdrnav {
namespace {

TEST(RunConfig, ReferenceFileMatchesBuiltInDefaults) {
  const RunConfig c = load_run_config(std::string(PDRNAV_CONFIG_DIR) + "/reference.yaml");
  const PdrParameters d;
  auto near = [](double a, double b) { return std::abs(a - b) <= 2e-3 * std::max(std::abs(b), 1e-12); };
  EXPECT_TRUE(near(c.pdr.alignment.duration_s, d.alignment.duration_s));
  EXPECT_TRUE(near(c.pdr.alignment.min_stance_s, d.alignment.min_stance_s));
  EXPECT_TRUE(near(c.pdr.alignment.max_accel_dev_mps2, d.alignment.max_accel_dev_mps2));
  EXPECT_TRUE(near(c.pdr.timing.max_gap_s, d.timing.max_gap_s));
  EXPECT_TRUE(near(c.pdr.timing.max_step_s, d.timing.max_step_s));
  EXPECT_TRUE(near(c.pdr.timing.min_dt_fraction, d.timing.min_dt_fraction));
  EXPECT_TRUE(near(c.pdr.detector.window_s, d.detector.window_s));
  EXPECT_TRUE(near(c.pdr.detector.sigma_accel_mps2, d.detector.sigma_accel_mps2));
  EXPECT_TRUE(near(c.pdr.detector.sigma_gyro_rad_s, d.detector.sigma_gyro_rad_s));
  EXPECT_TRUE(near(c.pdr.detector.threshold, d.detector.threshold));
  EXPECT_EQ(c.pdr.detector.adaptive, d.detector.adaptive);
  EXPECT_TRUE(near(c.pdr.detector.adaptive_max_threshold, d.detector.adaptive_max_threshold));
  EXPECT_TRUE(near(c.pdr.detector.adaptive_fraction, d.detector.adaptive_fraction));
  EXPECT_TRUE(near(c.pdr.detector.adaptive_horizon_s, d.detector.adaptive_horizon_s));
  EXPECT_TRUE(near(c.pdr.detector.min_stance_s, d.detector.min_stance_s));
  EXPECT_TRUE(near(c.pdr.detector.velocity_gate_chi2, d.detector.velocity_gate_chi2));
  EXPECT_TRUE(near(c.pdr.detector.stance_motion_window_s, d.detector.stance_motion_window_s));
  EXPECT_TRUE(near(c.pdr.detector.stance_max_velocity_mps, d.detector.stance_max_velocity_mps));
  EXPECT_TRUE(near(c.pdr.filter.gravity_mps2, d.filter.gravity_mps2));
  EXPECT_TRUE(near(c.pdr.filter.accel_noise_mps2, d.filter.accel_noise_mps2));
  EXPECT_TRUE(near(c.pdr.filter.gyro_noise_rad_s, d.filter.gyro_noise_rad_s));
  EXPECT_TRUE(near(c.pdr.filter.accel_bias_walk_mps2_sqrt_s, d.filter.accel_bias_walk_mps2_sqrt_s));
  EXPECT_TRUE(near(c.pdr.filter.gyro_bias_walk_rad_s_sqrt_s, d.filter.gyro_bias_walk_rad_s_sqrt_s));
  EXPECT_TRUE(near(c.pdr.filter.zupt_noise_mps, d.filter.zupt_noise_mps));
  EXPECT_TRUE(near(c.pdr.filter.zupt_lever_arm_m, d.filter.zupt_lever_arm_m));
  EXPECT_TRUE(near(c.pdr.filter.rolling_height_m, d.filter.rolling_height_m));
  EXPECT_TRUE(near(c.pdr.filter.rolling_height_sigma_m, d.filter.rolling_height_sigma_m));
  EXPECT_TRUE(near(c.pdr.filter.rolling_height_walk_m_sqrt_s, d.filter.rolling_height_walk_m_sqrt_s));
  EXPECT_EQ(c.pdr.filter.zaru, d.filter.zaru);
  EXPECT_TRUE(near(c.pdr.filter.zaru_min_stance_s, d.filter.zaru_min_stance_s));
  EXPECT_TRUE(near(c.pdr.filter.zaru_noise_rad_s, d.filter.zaru_noise_rad_s));
  EXPECT_TRUE(near(c.pdr.filter.zaru_block_s, d.filter.zaru_block_s));
  EXPECT_TRUE(near(c.pdr.filter.saturated_rate_sigma_rad_s, d.filter.saturated_rate_sigma_rad_s));
  EXPECT_TRUE(near(c.pdr.filter.initial_tilt_sigma_rad, d.filter.initial_tilt_sigma_rad));
  EXPECT_TRUE(near(c.pdr.filter.initial_heading_sigma_rad, d.filter.initial_heading_sigma_rad));
  EXPECT_TRUE(near(c.pdr.filter.initial_accel_bias_sigma_mps2, d.filter.initial_accel_bias_sigma_mps2));
  EXPECT_TRUE(near(c.pdr.filter.initial_gyro_bias_sigma_rad_s, d.filter.initial_gyro_bias_sigma_rad_s));
}

TEST(RunConfig, UnknownKeyIsRejectedWithLineAndPath) {
  const auto node = ConfigNode::parse("pdr:\n  filter:\n    zupt_noise: 0.1\n", "mem.yaml");
  try {
    run_config_from(node);
    FAIL() << "accepted an unknown key";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mem.yaml:3: pdr.filter.zupt_noise: unknown key"), std::string::npos) << e.what();
  }
}

TEST(RunConfig, OutOfRangeValueIsRejected) {
  const auto node = ConfigNode::parse("pdr:\n  detector:\n    adaptive_fraction: 1.5\n", "mem.yaml");
  EXPECT_THROW(run_config_from(node), ConfigError);
}

}  // namespace
}  // namespace pdrnav
