#pragma once
// What the PDR core hands to everything downstream, once per footfall (at the end of each
// stance). Heading-aiding modules consume exactly this (the paper's "black box" output,
// section 2): position and heading at footfall intervals plus the stance-averaged
// accelerometer and magnetometer readings.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace pdrnav {

struct Footfall {
  std::uint64_t index = 0;                 // 0, 1, 2, ... in order
  double t = 0.0;                          // end of the stance, s
  double stance_start_t = 0.0;             // first still sample of the stance, s
  std::uint32_t stance_samples = 0;
  // The stride up to this footfall crossed a gap in the samples, bridged with the walker's
  // last stride (gap_bridge.hpp): its step and heading are partly a guess.
  bool bridged = false;

  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // ENU from the start point, m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // after the ZUPT, m/s
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body FLU -> ENU
  Eigen::Vector3d step = Eigen::Vector3d::Zero();      // position change since the last footfall

  double heading_rad = 0.0;        // PDR heading: compass, clockwise from north, wrapped to [0, 2pi)
  double heading_increment_rad = 0.0;  // clockwise heading change since the last footfall
  double dt_since_last = 0.0;      // s since the last footfall (0 for the first)
  double turn_rate_rad_s = 0.0;    // clockwise rate of turn about the vertical over the stride
  double gyro_z_rad_s = 0.0;       // mean bias-corrected body z gyro over the stance

  // Tilt from the accelerometer alone at this footfall (ZYX Euler, as the paper's Eq. 1 uses).
  double accel_roll_rad = 0.0;
  double accel_pitch_rad = 0.0;
  Eigen::Vector3d mean_specific_force = Eigen::Vector3d::Zero();  // body, m/s^2, bias-corrected
  Eigen::Vector3d mean_mag = Eigen::Vector3d::Zero();             // body, uT (zero if none)
  bool has_mag = false;

  Eigen::Matrix3d position_covariance = Eigen::Matrix3d::Zero();  // m^2
  double heading_variance = 0.0;                                  // rad^2
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();            // estimated, rad/s
  Eigen::Matrix3d gyro_bias_covariance = Eigen::Matrix3d::Zero();  // its covariance, (rad/s)^2, body
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();           // estimated, m/s^2
  double rolling_height_m = 0.0;   // sensor above the sole's rolling contact, estimated (error_state_filter.hpp)

  // What the filter corrected while the walker stood still (a stop longer than
  // zaru_min_stance_s): part of step and heading_increment_rad above, but not motion. The
  // zero angular rate update then sees the gyro bias, and the correlations carry that back
  // as the heading and position drift the PDR track had gathered since the start (a
  // 60-s stop after 30 min turned the PDR heading by 19 deg in the trail scenario). A track
  // whose heading an absolute aid holds never had that drift: it takes these out.
  Eigen::Vector3d rest_position_correction = Eigen::Vector3d::Zero();  // m, ENU
  double rest_heading_correction_rad = 0.0;                           // clockwise
};

}  // namespace pdrnav
