#include "pdrnav/magnetometer/calibration_turn_detector.hpp"

#include <cmath>
#include <numbers>

namespace pdrnav::magnetometer {

CalibrationTurnDetector::CalibrationTurnDetector(const TurnDetectorParams& params) : p_(params) {}

bool CalibrationTurnDetector::add(double t, double increment, const std::optional<Eigen::Vector3d>& field_uT) {
  turn_.clear();
  heading_rad_ += increment;
  if (!field_uT) return false;
  points_.push_back({t, *field_uT, heading_rad_});
  while (!points_.empty() && t - points_.front().t > p_.max_duration_s) points_.pop_front();
  // The shortest stretch ending now that holds a full turn: the latest start that is a turn
  // away from here.
  const double full = p_.turn_deg * std::numbers::pi / 180.0;
  for (std::size_t j = points_.size(); j-- > 0;) {
    if (std::abs(heading_rad_ - points_[j].pdr_heading_rad) < full) continue;
    if (points_.size() - j < p_.min_points) return false;
    turn_start_ = j;
    turn_.assign(points_.begin() + static_cast<std::ptrdiff_t>(j), points_.end());
    return true;
  }
  return false;
}

void CalibrationTurnDetector::consume(bool accepted) {
  if (accepted) {
    points_.clear();
  } else {
    const std::size_t n = points_.size() - turn_start_;
    points_.erase(points_.begin(), points_.begin() + static_cast<std::ptrdiff_t>(turn_start_ + n / 2));
  }
  turn_.clear();
}

}  // namespace pdrnav::magnetometer
