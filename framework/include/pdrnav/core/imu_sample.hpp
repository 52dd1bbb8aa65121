#pragma once
// One IMU sample in canonical units and frames, after the sensor profile has mapped it:
// time in s, gyro in rad/s, specific force in m/s^2, magnetic field in uT, all in body FLU.
#include <Eigen/Core>

namespace pdrnav {

struct ImuSample {
  double t = 0.0;
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();
  Eigen::Vector3d mag = Eigen::Vector3d::Zero();
  bool has_mag = false;
};

}  // namespace pdrnav
