// SensorProfile::load on arbitrary YAML. Oracles: no crash or undocumented exception; a
// profile that loads is usable: finite unit scales, a right-handed orthonormal axes matrix,
// a positive finite rate when there is no time column or the time is a sample index, an
// accelerometer range >= 0, a mount yaw within [-pi, pi]; and ImuLogReader accepts a log built
// from the profile's own columns or refuses it with a documented error.
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "imu_replay.hpp"
#include "pdrnav/io/sensor_profile.hpp"

namespace {

// A two-row log whose header has every name the profile asks for (at its index, when the
// profile mixes names and indices) and "1" in every cell.
std::string log_for(const pdrnav::SensorProfile& p) {
  std::vector<const pdrnav::SensorProfile::Column*> cols;
  if (p.time) cols.push_back(&*p.time);
  for (int i = 0; i < 3; ++i) cols.push_back(&p.gyro[i]), cols.push_back(&p.accel[i]);
  if (p.mag)
    for (const auto& c : *p.mag) cols.push_back(&c);
  std::vector<std::string> header;
  for (const auto* c : cols)
    if (c->index >= 0 && c->index < 64) header.resize(std::max(header.size(), std::size_t(c->index) + 1));
  for (std::size_t i = 0; i < header.size(); ++i) header[i] = "c" + std::to_string(i);
  for (const auto* c : cols)
    if (c->index < 0) header.push_back(c->name);
  const std::string d(1, p.delimiter);
  std::string text, row;
  for (std::size_t i = 0; i < header.size(); ++i) {
    text += (i ? d : "") + header[i];
    row += (i ? d : "") + std::to_string(i + 1);
  }
  return (p.has_header ? text + "\n" : "") + row + "\n" + row + "\n";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pdrnav_fuzz;
  const std::string path = write_file("profile.yaml", data, size);
  pdrnav::SensorProfile p;
  const std::string error = expect_documented([&] { p = pdrnav::SensorProfile::load(path); });
  if (!error.empty()) return 0;

  require(std::isfinite(p.time_to_s) && p.time_to_s > 0, "loaded profile: time scale not finite and positive");
  require(std::isfinite(p.gyro_to_rad_s) && p.gyro_to_rad_s != 0, "loaded profile: gyro scale");
  require(std::isfinite(p.accel_to_m_s2) && p.accel_to_m_s2 != 0, "loaded profile: accel scale");
  require(std::isfinite(p.mag_to_uT) && p.mag_to_uT != 0, "loaded profile: mag scale");
  require(std::isfinite(p.gyro_range_rad_s) && p.gyro_range_rad_s >= 0, "loaded profile: gyro range");
  require(std::isfinite(p.gyro_bias_rad_s) && p.gyro_bias_rad_s >= 0, "loaded profile: gyro bias");
  require(p.time || (std::isfinite(p.rate_hz) && p.rate_hz > 0), "loaded profile: no time column and no usable rate_hz");
  require(!p.time_is_sample_index || (p.time && std::isfinite(p.rate_hz) && p.rate_hz > 0),
          "loaded profile: a sample-index time without a time column or a usable rate_hz");
  require(std::isfinite(p.accel_range_mps2) && p.accel_range_mps2 >= 0, "loaded profile: accel range");
  require(!p.mount_yaw_rad || (std::isfinite(*p.mount_yaw_rad) && std::abs(*p.mount_yaw_rad) <= 3.14159266),
          "loaded profile: mount yaw outside [-pi, pi]");
  require(p.axes_to_flu.allFinite() && std::abs(p.axes_to_flu.determinant() - 1.0) < 1e-3 &&
              (p.axes_to_flu * p.axes_to_flu.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-3,
          "loaded profile: axes_to_flu is not a rotation");

  const std::string log = log_for(p);
  const std::string log_path = write_file("imu.csv", log.data(), log.size());
  replay_imu_log(log_path, p, {});
  return 0;
}
