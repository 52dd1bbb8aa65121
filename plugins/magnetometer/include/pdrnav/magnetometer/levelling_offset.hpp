#pragma once
// The levelled field's offset that an accelerometer-bias error puts there. The PDR filter
// levels the foot so that its attitude explains the stance's specific force with its own
// accel bias estimate b: an error db = b_true - b tilts the attitude by phi, phi x z = R db / g
// (R: body to level, first order). Levelling then leaks the vertical field Z (positive down)
// into the horizontal: dc_h = (Z / g) (R db)_h. At 73 deg dip Z = 3.3 H, so 8 mg of
// unlearnt x bias turns the heading by up to 1.5 deg, and the error turns with the walker.
//
// In the walker's heading frame (level, x forward) the offset is fixed while the field turns
// with every change of heading, so over a calibration turn the levelled readings lie on a
// circle about the offset. Its centre measures (R db)_h, which no body-frame fit of the
// field can see (the body-frame calibration never uses the attitude). Later footfalls follow
// the filter's bias estimate: e(t) = e_fit + (R (b_fit - b(t)))_h.
//
// Per power-on, not saved with the calibration: a turn-on bias changes every time the sensor
// is switched on, and the filter's estimate starts afresh. Any other fixed heading-frame
// offset (a vertical hard iron that the stance's pitch turns into the horizontal) is
// measured with it.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pdrnav/magnetometer/magnetometer_calibration.hpp"

namespace pdrnav::magnetometer {

struct LevellingOffsetParams {
  bool enabled = true;
  // The circle's radial RMS: above it the turn was not clean enough to place a centre.
  double max_residual_rms_uT = 1.0;
  // An accel error beyond this is not a bias error that the filter left (a good MEMS unit's
  // turn-on bias is a few mg): the offset came from something else and is not used.
  double max_accel_error_mps2 = 0.2;
};

// One levelled reading of a calibration turn: the corrected field in the heading frame of its
// own attitude, that attitude's tilt, and the PDR filter's accel bias then.
struct LevelledReading {
  Eigen::Vector3d field_uT = Eigen::Vector3d::Zero();  // x forward, y left, z up
  Tilt tilt;
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();  // body
};

class LevellingOffset {
 public:
  explicit LevellingOffset(const LevellingOffsetParams& params = {}) : p_(params) {}

  // Fits the circle of a full turn's readings. Returns "" when the offset was taken, else why
  // not (the previous offset, if any, stays).
  std::string fit(const std::vector<LevelledReading>& turn);
  // The offset to subtract from a levelled field c (heading frame) taken at this tilt with
  // this accel bias estimate. Zero before any fit.
  Eigen::Vector2d offset_uT(const Eigen::Vector3d& c, const Tilt& tilt, const Eigen::Vector3d& accel_bias_mps2) const;

  bool fitted() const { return accel_error_.has_value(); }
  // (R db)_h at the fit, m/s^2, heading frame; zero before any fit.
  Eigen::Vector2d accel_error_mps2() const { return accel_error_.value_or(Eigen::Vector2d::Zero()); }

 private:
  LevellingOffsetParams p_;
  std::optional<Eigen::Vector2d> accel_error_;  // e_fit
  Eigen::Vector3d bias_at_fit_ = Eigen::Vector3d::Zero();
};

}  // namespace pdrnav::magnetometer
