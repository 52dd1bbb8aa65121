#include "pdrnav/magnetometer/calibration_turn_detector.hpp"

#include <cmath>
#include <numbers>

namespace pdrnav::magnetometer {

CalibrationTurnDetector::CalibrationTurnDetector(const TurnDetectorParams& params) : p_(params) {}

bool CalibrationTurnDetector::add(double t, double increment, const std::vector<TurnReading>& readings) {
  turn_.clear();
  heading_rad_ += increment;
  straight_in_row_ = std::abs(increment) < p_.straight_turn_deg * std::numbers::pi / 180.0 ? straight_in_row_ + 1 : 0;
  if (p_.straight_footfalls > 0 && straight_in_row_ >= p_.straight_footfalls) points_.clear();
  if (readings.empty()) return false;
  ++footfalls_;
  for (const auto& r : readings) points_.push_back({t, r, heading_rad_, footfalls_});
  while (!points_.empty() && t - points_.front().t > p_.max_duration_s) points_.pop_front();
  // The shortest stretch ending now that holds a full turn: the latest start that is a turn
  // away from here (the first reading of that footfall).
  const double full = p_.turn_deg * std::numbers::pi / 180.0;
  for (std::size_t j = points_.size(); j-- > 0;) {
    if (std::abs(heading_rad_ - points_[j].pdr_heading_rad) < full) continue;
    while (j > 0 && points_[j - 1].footfall == points_[j].footfall) --j;
    if (footfalls_ - points_[j].footfall + 1 < p_.min_points) return false;
    turn_start_ = j;
    turn_.assign(points_.begin() + static_cast<std::ptrdiff_t>(j), points_.end());
    return true;
  }
  return false;
}

std::size_t CalibrationTurnDetector::turn_footfalls() const {
  return turn_.empty() ? 0 : turn_.back().footfall - turn_.front().footfall + 1;
}

void CalibrationTurnDetector::consume(bool accepted) {
  if (accepted) {
    points_.clear();
  } else {
    // Drop up to the turn's middle footfall.
    const std::size_t mid = (points_[turn_start_].footfall + footfalls_ + 1) / 2;
    while (!points_.empty() && points_.front().footfall < mid) points_.pop_front();
  }
  turn_.clear();
}

}  // namespace pdrnav::magnetometer
