// Sensor profiles: the YAML schema, its validation messages, and the three shipped profiles.
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "config_errors.hpp"

#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "pdrnav/common/error.hpp"
#include "pdrnav/config/config_node.hpp"
#include "pdrnav/io/sensor_profile.hpp"

namespace pdrnav {
namespace {

const std::string kSensors = std::string(PDRNAV_CONFIG_DIR) + "/sensors/";

using testing::parse_profile;
using testing::profile_error;


const std::string kMinimal =
    "columns:\n"
    "  time: t\n"
    "  gyro: [gx, gy, gz]\n"
    "  accel: [ax, ay, az]\n"
    "time_unit: s\n"
    "gyro_unit: rad/s\n"
    "accel_unit: m/s^2\n"
    "axes: [x, y, z]\n";

TEST(SensorProfile, CanonicalDescribesTheCanonicalCsv) {
  const SensorProfile p = SensorProfile::canonical();
  EXPECT_TRUE(p.has_header);
  EXPECT_EQ(p.delimiter, ',');
  ASSERT_TRUE(p.time);
  EXPECT_EQ(p.time->name, "t");
  EXPECT_EQ(p.gyro[2].name, "gz");
  EXPECT_EQ(p.accel[0].name, "ax");
  ASSERT_TRUE(p.mag);
  EXPECT_EQ((*p.mag)[1].name, "my");
  EXPECT_TRUE(p.mag_optional);
  EXPECT_EQ(p.gyro_to_rad_s, 1.0);
  EXPECT_EQ(p.accel_to_m_s2, 1.0);
  EXPECT_EQ(p.mag_to_uT, 1.0);
  EXPECT_EQ(p.axes_to_flu, Eigen::Matrix3d::Identity());
}

TEST(SensorProfile, MinimalProfileLoads) {
  const SensorProfile p = parse_profile(kMinimal);
  EXPECT_EQ(p.name, "p");  // defaults to the file stem
  ASSERT_TRUE(p.time);
  EXPECT_EQ(p.time->name, "t");
  EXPECT_FALSE(p.mag);
  EXPECT_EQ(p.axes_to_flu, Eigen::Matrix3d::Identity());
}

TEST(SensorProfile, UnitsScaleToSi) {
  const SensorProfile p = parse_profile(
      "columns: {time: 0, gyro: [1, 2, 3], accel: [4, 5, 6], mag: [7, 8, 9]}\n"
      "time_unit: ms\ngyro_unit: deg/s\naccel_unit: g\nmag_unit: gauss\naxes: [x, y, z]\n");
  EXPECT_EQ(p.time->index, 0);
  EXPECT_EQ(p.gyro[0].index, 1);
  EXPECT_EQ((*p.mag)[2].index, 9);
  EXPECT_DOUBLE_EQ(p.time_to_s, 1e-3);
  EXPECT_DOUBLE_EQ(p.gyro_to_rad_s, std::numbers::pi / 180.0);
  EXPECT_DOUBLE_EQ(p.accel_to_m_s2, 9.80665);
  EXPECT_DOUBLE_EQ(p.mag_to_uT, 100.0);
  EXPECT_DOUBLE_EQ(parse_profile("columns: {time: 0, gyro: [1, 2, 3], accel: [4, 5, 6], mag: [7, 8, 9]}\n"
                         "time_unit: us\ngyro_unit: rad/s\naccel_unit: m/s^2\nmag_unit: mG\naxes: [x, y, z]\n")
                       .mag_to_uT,
                   0.1);
  EXPECT_DOUBLE_EQ(parse_profile("columns: {time: 0, gyro: [1, 2, 3], accel: [4, 5, 6], mag: [7, 8, 9]}\n"
                         "time_unit: us\ngyro_unit: rad/s\naccel_unit: m/s^2\nmag_unit: nT\naxes: [x, y, z]\n")
                       .mag_to_uT,
                   1e-3);
}

TEST(SensorProfile, SignedPermutationAxes) {
  std::string yaml = kMinimal;
  yaml.replace(yaml.find("axes: [x, y, z]"), 15, "axes: [x, -y, -z]");
  const Eigen::Matrix3d m = parse_profile(yaml).axes_to_flu;
  EXPECT_EQ(m * Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, -2, -3));
  yaml = kMinimal;
  yaml.replace(yaml.find("axes: [x, y, z]"), 15, "axes: [y, -x, z]");
  EXPECT_EQ(parse_profile(yaml).axes_to_flu * Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(2, -1, 3));
}

TEST(SensorProfile, RotationMatrixAxes) {
  std::string yaml = kMinimal;
  // 45 degrees about y: a toe-down mount.
  const std::string rot =
      "axes: [[0.7071067811865476, 0, 0.7071067811865476], [0, 1, 0], [-0.7071067811865476, 0, 0.7071067811865476]]";
  yaml.replace(yaml.find("axes: [x, y, z]"), 15, rot);
  EXPECT_NEAR(parse_profile(yaml).axes_to_flu.determinant(), 1.0, 1e-6);
  yaml = kMinimal;
  yaml.replace(yaml.find("axes: [x, y, z]"), 15, "axes: [[1, 0, 0], [0, 1, 0], [0, 0.5, 1]]");
  EXPECT_NE(profile_error(yaml).find("not orthonormal"), std::string::npos) << profile_error(yaml);
}

TEST(SensorProfile, LeftHandedAxesRejected) {
  std::string yaml = kMinimal;
  yaml.replace(yaml.find("axes: [x, y, z]"), 15, "axes: [x, y, -z]");
  const std::string e = profile_error(yaml);
  EXPECT_NE(e.find("p.yaml:8: axes:"), std::string::npos) << e;
  EXPECT_NE(e.find("left-handed"), std::string::npos) << e;
  yaml = kMinimal;
  yaml.replace(yaml.find("axes: [x, y, z]"), 15, "axes: [[1, 0, 0], [0, 1, 0], [0, 0, -1]]");
  EXPECT_NE(profile_error(yaml).find("left-handed"), std::string::npos) << profile_error(yaml);
}

TEST(SensorProfile, AxesMustBeAPermutation) {
  std::string yaml = kMinimal;
  yaml.replace(yaml.find("axes: [x, y, z]"), 15, "axes: [x, -x, z]");
  EXPECT_NE(profile_error(yaml).find("[x, -x, z] is not a signed permutation: each of x, y, z must appear exactly once (y missing)"), std::string::npos) << profile_error(yaml);
  yaml = kMinimal;
  yaml.replace(yaml.find("axes: [x, y, z]"), 15, "axes: [x, y, up]");
  EXPECT_NE(profile_error(yaml).find("axes[2]: 'up' is not one of"), std::string::npos) << profile_error(yaml);
  yaml = kMinimal;
  yaml.replace(yaml.find("axes: [x, y, z]"), 15, "axes: [x, y]");
  EXPECT_NE(profile_error(yaml).find("p.yaml:8: axes:"), std::string::npos) << profile_error(yaml);
}

TEST(SensorProfile, UnknownKeysNameFileLineAndPath) {
  std::string e = profile_error(kMinimal + "gyro_units: deg/s\n");
  EXPECT_NE(e.find("p.yaml:9: gyro_units: unknown key"), std::string::npos) << e;
  std::string yaml = kMinimal;
  yaml.replace(yaml.find("  accel:"), 8, "  acel:");
  e = profile_error(yaml);
  EXPECT_NE(e.find("p.yaml:4: columns.acel: unknown key"), std::string::npos) << e;
}

TEST(SensorProfile, BadValuesNameFileLineAndPath) {
  std::string yaml = kMinimal;
  yaml.replace(yaml.find("rad/s"), 5, "rpm");
  std::string e = profile_error(yaml);
  EXPECT_NE(e.find("p.yaml:6: gyro_unit: 'rpm' is not one of"), std::string::npos) << e;

  yaml = kMinimal;
  yaml.erase(yaml.find("accel_unit"), std::string("accel_unit: m/s^2\n").size());
  EXPECT_NE(profile_error(yaml).find("accel_unit: required"), std::string::npos) << profile_error(yaml);

  e = profile_error(kMinimal + "delimiter: ab\n");
  EXPECT_NE(e.find("p.yaml:9: delimiter:"), std::string::npos) << e;

  e = profile_error(kMinimal + "header: maybe\n");
  EXPECT_NE(e.find("p.yaml:9: header: expected true or false"), std::string::npos) << e;

  yaml = kMinimal;
  yaml.replace(yaml.find("[gx, gy, gz]"), 12, "[gx, gy]");
  e = profile_error(yaml);
  EXPECT_NE(e.find("p.yaml:3: columns.gyro: expected a list of 3 columns"), std::string::npos) << e;

  yaml = kMinimal;
  yaml.replace(yaml.find("[ax, ay, az]"), 12, "[ax, gy, az]");
  e = profile_error(yaml);
  EXPECT_NE(e.find("columns.accel[1] reads the same column as columns.gyro[1]"), std::string::npos) << e;
}

TEST(SensorProfile, TimeComesFromAColumnOrFromRateHz) {
  const std::string no_time =
      "header: false\ncolumns: {gyro: [0, 1, 2], accel: [3, 4, 5]}\n"
      "gyro_unit: rad/s\naccel_unit: m/s^2\naxes: [x, y, z]\n";
  std::string e = profile_error(no_time);
  EXPECT_NE(e.find("rate_hz: required when there is no time column"), std::string::npos) << e;
  EXPECT_DOUBLE_EQ(parse_profile(no_time + "rate_hz: 100\n").rate_hz, 100.0);
  e = profile_error(no_time + "rate_hz: 0\n");
  EXPECT_NE(e.find("p.yaml:6: rate_hz: must be positive"), std::string::npos) << e;
  e = profile_error(no_time + "rate_hz: 100\ntime_unit: ms\n");
  EXPECT_NE(e.find("time_unit: there is no time column"), std::string::npos) << e;
  e = profile_error(kMinimal + "rate_hz: 100\n");
  EXPECT_NE(e.find("rate_hz: only used without a time column"), std::string::npos) << e;
}

TEST(SensorProfile, NamesNeedAHeader) {
  const std::string e = profile_error("header: false\n" + kMinimal);
  EXPECT_NE(e.find("p.yaml:3: columns.time: column 't' is chosen by name, which needs header: true"),
            std::string::npos)
      << e;
}

TEST(SensorProfile, DelimiterChoices) {
  EXPECT_EQ(parse_profile(kMinimal + "delimiter: tab\n").delimiter, '\t');
  EXPECT_EQ(parse_profile(kMinimal + "delimiter: \"\\t\"\n").delimiter, '\t');
  EXPECT_EQ(parse_profile(kMinimal + "delimiter: \";\"\n").delimiter, ';');
}

TEST(SensorProfile, LoadReadsAFileAndNamesIt) {
  const auto file = std::filesystem::path(::testing::TempDir()) / "pdrnav_profile_load.yaml";
  {
    std::ofstream out(file);
    out << kMinimal << "bogus: 1\n";
  }
  try {
    SensorProfile::load(file.string());
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string() + ":9: bogus: unknown key"), std::string::npos) << e.what();
  }
  std::filesystem::remove(file);
  EXPECT_THROW(SensorProfile::load(file.string()), ConfigError);
}

TEST(SensorProfile, ShippedLordProfile) {
  const SensorProfile p = SensorProfile::load(kSensors + "lord-3dm-gx5-25.yaml");
  EXPECT_EQ(p.name, "lord-3dm-gx5-25");
  ASSERT_TRUE(p.time);
  EXPECT_EQ(p.time->name, "Time");
  EXPECT_EQ(p.accel[0].name, "scaledAccelX");
  ASSERT_TRUE(p.mag);
  EXPECT_FALSE(p.mag_optional);
  EXPECT_DOUBLE_EQ(p.accel_to_m_s2, 9.80665);
  EXPECT_DOUBLE_EQ(p.mag_to_uT, 100.0);
  EXPECT_EQ(p.axes_to_flu * Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, -2, -3));
}

TEST(SensorProfile, ShippedXioProfile) {
  const SensorProfile p = SensorProfile::load(kSensors + "xio-ngimu.yaml");
  EXPECT_EQ(p.time->name, "Time (s)");
  EXPECT_EQ(p.gyro[1].name, "Gyroscope Y (deg/s)");
  EXPECT_FALSE(p.mag);
  EXPECT_DOUBLE_EQ(p.gyro_to_rad_s, std::numbers::pi / 180.0);
  EXPECT_EQ(p.axes_to_flu, Eigen::Matrix3d::Identity());
}

TEST(SensorProfile, ShippedOpenShoeProfile) {
  const SensorProfile p = SensorProfile::load(kSensors + "openshoe.yaml");
  EXPECT_FALSE(p.has_header);
  EXPECT_FALSE(p.time);
  EXPECT_DOUBLE_EQ(p.rate_hz, 820.0);
  EXPECT_EQ(p.accel[0].index, 0);
  EXPECT_EQ(p.gyro[2].index, 5);
  EXPECT_EQ(p.axes_to_flu, Eigen::Matrix3d::Identity());
}

}  // namespace
}  // namespace pdrnav
