// Sensor-profile keys of issue 12: time_unit: samples (a sample index as the clock, with
// rate_hz), accel_range_g (the accelerometer's full scale) and mount_yaw_deg (the walking
// direction's yaw in the sensor's levelled frame).
#include <gtest/gtest.h>

#include "config_errors.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "pdrnav/common/error.hpp"
#include "pdrnav/config/config_node.hpp"
#include "pdrnav/core/pdr_parameters.hpp"
#include "pdrnav/io/sensor_profile.hpp"
#include "pdrnav/pipeline/run_job.hpp"

namespace pdrnav {
namespace {

const std::string kSensors = std::string(PDRNAV_CONFIG_DIR) + "/sensors/";
constexpr double kG = 9.80665;

using testing::parse_profile;
using testing::profile_error;


// A profile with a time column in `time_unit` and the extra lines after it.
std::string profile(const std::string& time_unit, const std::string& extra = "") {
  return "columns:\n"
         "  time: time_index\n"
         "  gyro: [gx, gy, gz]\n"
         "  accel: [ax, ay, az]\n"
         "time_unit: " + time_unit + "\n"
         "gyro_unit: deg/s\n"
         "accel_unit: g\n"
         "axes: [x, y, z]\n" + extra;
}

TEST(SensorProfileKeys, ASampleIndexNeedsTheRateItWasSampledAt) {
  const SensorProfile p = parse_profile(profile("samples", "rate_hz: 100\n"));
  EXPECT_TRUE(p.time_is_sample_index);
  EXPECT_EQ(p.rate_hz, 100.0);
  EXPECT_EQ(p.time_to_s, 1.0);  // the seconds scale is not used for an index

  EXPECT_EQ(profile_error(profile("samples")),
            "p.yaml:5: time_unit: samples needs rate_hz (the device's fixed sample rate in Hz): t = index / rate_hz");
  EXPECT_EQ(profile_error(profile("samples", "rate_hz: 0\n")), "p.yaml:9: rate_hz: must be positive");
  EXPECT_NE(profile_error(profile("samples", "rate_hz: -5\n")).find("p.yaml:9: rate_hz: value -5 out of range"), std::string::npos);
}

TEST(SensorProfileKeys, SecondsStayAsTheyWereAndRateHzStaysRefusedWithThem) {
  const SensorProfile ms = parse_profile(profile("ms"));
  EXPECT_FALSE(ms.time_is_sample_index);
  EXPECT_EQ(ms.time_to_s, 1e-3);
  EXPECT_EQ(profile_error(profile("s", "rate_hz: 100\n")),
            "p.yaml:9: rate_hz: only used without a time column or with time_unit: samples; remove it or columns.time");
  EXPECT_EQ(profile_error(profile("ticks")), "p.yaml:5: time_unit: 'ticks' is not one of: s, ms, us, ns, samples");
}

TEST(SensorProfileKeys, AccelRangeIsInGWhateverTheUnit) {
  EXPECT_EQ(parse_profile(profile("s")).accel_range_mps2, 0.0);  // unknown
  EXPECT_DOUBLE_EQ(parse_profile(profile("s", "accel_range_g: 16\n")).accel_range_mps2, 16 * kG);
  std::string si = profile("s", "accel_range_g: 8\n");
  si.replace(si.find("accel_unit: g"), 13, "accel_unit: m/s^2");
  EXPECT_DOUBLE_EQ(parse_profile(si).accel_range_mps2, 8 * kG);
  EXPECT_NE(profile_error(profile("s", "accel_range_g: -1\n")).find("p.yaml:9: accel_range_g: value -1 out of range"),
            std::string::npos);
  EXPECT_NE(profile_error(profile("s", "accel_range_g: lots\n")).find("p.yaml:9: accel_range_g:"), std::string::npos);
}

TEST(SensorProfileKeys, TheRangeBecomesTheCoresClipLevel) {
  // Like the gyro's: the last half percent of the range counts as clipped.
  const SensorProfile p = parse_profile(profile("s", "accel_range_g: 8\n"));
  const PdrParameters params = effective_pdr_parameters(RunConfig{}, p);
  EXPECT_DOUBLE_EQ(params.filter.accel_saturation_mps2, 0.995 * 8 * kG);
  EXPECT_EQ(effective_pdr_parameters(RunConfig{}, parse_profile(profile("s"))).filter.accel_saturation_mps2, 0.0);
}

TEST(SensorProfileKeys, MountYawIsOptionalCompassDegreesWithinHalfATurn) {
  EXPECT_FALSE(parse_profile(profile("s")).mount_yaw_rad.has_value());
  EXPECT_FALSE(parse_profile(profile("s", "mount_yaw_deg: ~\n")).mount_yaw_rad.has_value());
  const SensorProfile right = parse_profile(profile("s", "mount_yaw_deg: 90\n"));
  ASSERT_TRUE(right.mount_yaw_rad.has_value());
  EXPECT_DOUBLE_EQ(*right.mount_yaw_rad, std::numbers::pi / 2);  // walking toward the sensor's right
  EXPECT_DOUBLE_EQ(*parse_profile(profile("s", "mount_yaw_deg: -180\n")).mount_yaw_rad, -std::numbers::pi);
  EXPECT_EQ(*parse_profile(profile("s", "mount_yaw_deg: 0\n")).mount_yaw_rad, 0.0);
  EXPECT_NE(profile_error(profile("s", "mount_yaw_deg: 190\n")).find("p.yaml:9: mount_yaw_deg: value 190 out of range"),
            std::string::npos);
  EXPECT_NE(profile_error(profile("s", "mount_yaw_deg: .nan\n")).find("p.yaml:9: mount_yaw_deg:"), std::string::npos);
  EXPECT_NE(profile_error(profile("s", "mount_yaw_deg: [1, 2]\n")).find("p.yaml:9: mount_yaw_deg:"), std::string::npos);
}

TEST(SensorProfileKeys, TheNgimuProfileClipsAt16g) {
  // The NGIMU datasheet's full scale (the older x-IMU's 8 g would be its own profile).
  const SensorProfile p = SensorProfile::load(kSensors + "xio-ngimu.yaml");
  EXPECT_DOUBLE_EQ(p.accel_range_mps2, 16 * kG);
  // The datasheet-less profiles leave it unknown.
  EXPECT_EQ(SensorProfile::load(kSensors + "lord-3dm-gx5-25.yaml").accel_range_mps2, 0.0);
  EXPECT_EQ(SensorProfile::load(kSensors + "openshoe.yaml").accel_range_mps2, 0.0);
}

}  // namespace
}  // namespace pdrnav
