#pragma once
// The trigger of the background calibration (paper section 3.5): notices on its own when the
// walker has turned a full circle about the vertical, judged by the PDR heading (the gyros,
// which no magnetic disturbance can fool), and hands over the body-frame field vectors of
// that turn for the fit. Whether the stretch was magnetically quiet is the fit's gates'
// verdict (outliers, residual, field radius against IGRF): a disturbance bends the circle.
#include <cstddef>
#include <deque>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "pdrnav/magnetometer/magnetometer_calibration.hpp"

namespace pdrnav::magnetometer {

struct TurnDetectorParams {
  // Net turn that counts as a full circle. Not 360: a circle walked exactly once measures
  // 359.x deg with a gyro scale error and would never count. The coverage gate then checks
  // that the fitted points really go all the way round.
  double turn_deg = 340.0;
  double max_duration_s = 120.0;  // a slower turn mixes places and gathers gyro drift
  std::size_t min_points = 12;    // footfalls with a field reading (a 3.5-m circle gives ~16)
  // A straight ends any turn in progress: this many footfalls in a row that each turn less
  // than straight_turn_deg. A circle's 1.4-m strides turn 5 deg even at a 16-m radius, and a
  // turn that a straight completes is no circle: the straight's readings are of other places
  // (a tunnel's rails: a turn "completed" by 80 s of heading drift along the rails was fitted).
  std::size_t straight_footfalls = 8;
  double straight_turn_deg = 5.0;
};

// One reading of a footfall's stance (several per footfall when the host passes them), with
// what levelling it needs later: the attitude's tilt then, and the PDR's accel bias estimate.
struct TurnReading {
  Eigen::Vector3d field_uT = Eigen::Vector3d::Zero();  // raw field, body frame
  Tilt tilt;
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();
};

struct TurnPoint {
  double t = 0.0;
  TurnReading reading;
  double pdr_heading_rad = 0.0;                        // the footfall's, unwrapped, clockwise
  std::size_t footfall = 0;                            // counts footfalls, for min_points
};

class CalibrationTurnDetector {
 public:
  explicit CalibrationTurnDetector(const TurnDetectorParams& params = {});

  // One footfall: its PDR heading increment (clockwise, rad) and its readings (none,
  // the stance mean, or the stance's own readings). True when the readings of the last full
  // turn are ready in turn().
  bool add(double t, double pdr_heading_increment_rad, const std::vector<TurnReading>& readings);
  const std::vector<TurnPoint>& turn() const { return turn_; }
  // Footfalls in turn().
  std::size_t turn_footfalls() const;
  // After the fit: accepted starts afresh; rejected drops the first half of the turn, so a
  // walker still circling gets another try half a turn later.
  void consume(bool accepted);

  const TurnDetectorParams& params() const { return p_; }

 private:
  TurnDetectorParams p_;
  std::deque<TurnPoint> points_;
  double heading_rad_ = 0.0;
  std::size_t footfalls_ = 0;
  std::size_t straight_in_row_ = 0;
  std::size_t turn_start_ = 0;  // index in points_ of turn().front()
  std::vector<TurnPoint> turn_;
};

}  // namespace pdrnav::magnetometer
