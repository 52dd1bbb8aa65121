#pragma once
// Turns footfalls into the fused track. Without heading aiding the fused heading is the PDR
// heading and positions are the PDR core's; heading-aiding modules (later) add a correction
// that rotates each step vector about the vertical.
#include <optional>
#include <string>

#include "pdrnav/core/footfall.hpp"
#include "pdrnav/track/mount_yaw_estimator.hpp"
#include "pdrnav/track/track_point.hpp"

namespace pdrnav {

class TrackBuilder {
 public:
  // fixed_mount_yaw_rad: a profile's mount_yaw_deg; without it the mount yaw is estimated.
  explicit TrackBuilder(std::optional<double> fixed_mount_yaw_rad = std::nullopt) : mount_yaw_(fixed_mount_yaw_rad) {}

  // The point for this footfall with the current heading correction (rad, clockwise), the
  // variance of the fused heading (< 0: the PDR core's own) and who set it. absolute_heading:
  // an aid holds the heading, so the PDR's own drift corrections made while the walker stood
  // (Footfall::rest_position_correction) are not this track's and are taken out of the step.
  const TrackPoint& add(const Footfall& f, double heading_correction_rad = 0.0, double heading_variance = -1.0,
                        const std::string& source = "pdr", const std::string& context = "",
                        bool absolute_heading = false);
  const TrackPoint& last() const { return point_; }
  // The walker is at `position` now (an operator's fix): the next steps go on from there.
  void place_at(const Eigen::Vector3d& position) {
    point_.position = position;
    started_ = true;
  }
  double distance_m() const { return distance_m_; }
  const MountYawEstimator& mount_yaw() const { return mount_yaw_; }

 private:
  MountYawEstimator mount_yaw_;
  TrackPoint point_;
  bool started_ = false;
  double distance_m_ = 0.0;
};

}  // namespace pdrnav
