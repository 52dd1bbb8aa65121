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
  double heading_rad = 0.0;        // fused compass heading, clockwise from north
  double pdr_heading_rad = 0.0;    // the PDR core's own heading
  double roll_rad = 0.0, pitch_rad = 0.0;  // accelerometer tilt at the footfall
  double step_length_m = 0.0;      // horizontal
  double sigma_horizontal_m = 0.0; // sqrt of the largest horizontal position variance
  double sigma_heading_rad = 0.0;
  std::string source = "pdr";      // who decided the heading: "pdr" or an aiding instance
  std::string context;             // environment context at this footfall ("" without aiding)
  double rolling_height_m = 0.0;   // the PDR core's estimate of the sensor's height above the rolling contact
};

}  // namespace pdrnav
