#pragma once
// One point of the fused track, once per footfall: what outputs (CSV, DDS, maps) consume.
#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace pdrnav {

struct TrackPoint {
  std::uint64_t index = 0;
  double t = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // ENU from the start point, m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  // Headings are compass, clockwise from north. heading_rad is what people are shown: the
  // walking direction, the fused heading of the sensor's x axis plus the mount yaw
  // (mount_yaw_estimator.hpp). The aids work on the sensor heading; positions never depend
  // on the mount yaw.
  double heading_rad = 0.0;        // fused walking direction
  double sensor_heading_rad = 0.0; // fused heading of the sensor's x axis
  double mount_yaw_rad = 0.0;      // walking direction minus sensor heading, [-pi, pi]
  double pdr_heading_rad = 0.0;    // the PDR core's own walking direction (its sensor heading + mount yaw)
  double roll_rad = 0.0, pitch_rad = 0.0;  // accelerometer tilt at the footfall
  double step_length_m = 0.0;      // horizontal
  double sigma_horizontal_m = 0.0; // sqrt of the largest horizontal position variance
  double sigma_heading_rad = 0.0;
  std::string source = "pdr";      // who decided the heading: "pdr" or an aiding instance
  std::string context;             // environment context at this footfall ("" without aiding)
  double rolling_height_m = 0.0;   // the PDR core's estimate of the sensor's height above the rolling contact
};

}  // namespace pdrnav
