#pragma once
// The mount yaw: the walking direction in the sensor's levelled frame, as a compass angle
// (walking heading = sensor heading + mount yaw). A boot mount is never exactly the one a
// profile's axes assume (docs/conventions.md), and a console drawing the sensor's x axis
// points the wrong way (LORD: ~160 deg off). For one mount the angle between each stride and
// the sensor heading over it is constant, so a robust median over strides gives it: strides
// are binned, the densest 40-deg arc is the forward walking, and the median inside +-45 deg
// of it ignores side-steps (+-90 deg) and backward steps (180 deg) as long as forward strides
// are the majority. Turning strides (where the sensor heading over the stride is ill-defined)
// and short shuffles are left out.
#include <array>
#include <cstdint>
#include <optional>

#include "pdrnav/core/footfall.hpp"

namespace pdrnav {

class MountYawEstimator {
 public:
  // A fixed mount yaw (a profile's mount_yaw_deg) skips the estimate.
  explicit MountYawEstimator(std::optional<double> fixed_rad = std::nullopt);

  // Every footfall in order; returns the current estimate (rad, [-pi, pi]).
  double add(const Footfall& f);
  double yaw_rad() const { return yaw_rad_; }
  // Strides the estimate rests on (0 with a fixed yaw, or before the first usable stride).
  std::uint64_t strides_used() const { return used_; }
  bool fixed() const { return fixed_; }

  // Strides shorter than this, or turning more than kMaxTurnRad, say nothing about the mount.
  static constexpr double kMinStrideM = 0.3;
  static constexpr double kMaxTurnRad = 20.0 * 3.14159265358979323846 / 180.0;

 private:
  static constexpr int kBins = 720;  // 0.5 deg
  void update_estimate();

  bool fixed_ = false;
  double yaw_rad_ = 0.0;
  std::uint64_t used_ = 0;
  std::array<std::uint32_t, kBins> bins_{};
  bool have_previous_ = false;
  double previous_heading_rad_ = 0.0;
};

}  // namespace pdrnav
