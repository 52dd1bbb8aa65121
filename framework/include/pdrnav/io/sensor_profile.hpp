#pragma once
// How a foreign IMU log maps to canonical samples: which columns, which units, which axes.
// Profiles live in config/sensors/*.yaml; the core never sees anything but canonical samples.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

namespace pdrnav {

class ConfigNode;

struct SensorProfile {
  // A column chosen by header name or by 0-based index. A name matches a header field that
  // equals it or ends with ":" + name (SensorConnect prefixes a device id).
  struct Column {
    std::string name;
    int index = -1;
  };

  std::string name = "canonical";
  bool has_header = true;
  char delimiter = ',';
  std::optional<Column> time;      // absent: times come from rate_hz
  double time_to_s = 1.0;
  // time_unit: samples: the time column is a sample index (a counter of samples, not of
  // packets) and t = index / rate_hz; the reader reports its skips and wraps.
  bool time_is_sample_index = false;
  double rate_hz = 0.0;            // without a time column, or with a sample index
  Column gyro[3];
  Column accel[3];
  std::optional<std::array<Column, 3>> mag;  // absent: the log has no magnetometer
  bool mag_optional = false;       // canonical: mag columns used when the header has them
  double gyro_to_rad_s = 1.0;
  double accel_to_m_s2 = 1.0;
  double mag_to_uT = 1.0;
  // Full-scale gyro range (gyro_range_deg_s in the file; 0 = unknown). Samples at the limit
  // are clipped, which the PDR core accounts for.
  double gyro_range_rad_s = 0.0;
  // Full-scale accelerometer range (accel_range_g; 0 = unknown), per axis. Samples at the
  // limit are clipped: counted, and never taken for a still foot.
  double accel_range_mps2 = 0.0;
  // The gyro's turn-on bias, 1-sigma (gyro_bias_deg_s; 0 = unknown: the filter's default
  // prior, pdr.filter.initial_gyro_bias_sigma_deg_s).
  double gyro_bias_rad_s = 0.0;
  // v_FLU = axes_to_flu * v_sensor; a signed permutation or any rotation.
  Eigen::Matrix3d axes_to_flu = Eigen::Matrix3d::Identity();
  // mount_yaw_deg: the walking direction's yaw from body x (after `axes`) in the levelled
  // frame, compass sense (clockwise seen from above, so +90 deg = toward -y, the sensor's
  // right): walking heading = sensor heading + mount yaw. In [-pi, pi]; absent: unknown.
  std::optional<double> mount_yaw_rad;

  // The canonical CSV: header t,gx,gy,gz,ax,ay,az[,mx,my,mz] in s, rad/s, m/s^2, uT, FLU.
  static SensorProfile canonical();
  // Loads and validates a profile file; unknown keys and bad values throw ConfigError.
  static SensorProfile load(const std::string& file);
  static SensorProfile from_config(const ConfigNode& node);
};

}  // namespace pdrnav
