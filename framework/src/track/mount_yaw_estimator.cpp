#include "pdrnav/track/mount_yaw_estimator.hpp"

#include <cmath>
#include <numbers>

#include "pdrnav/sdk/angles.hpp"

namespace pdrnav {

namespace {
constexpr double kBinRad = angles::kTwoPi / 720.0;
constexpr int kModeHalfWidthBins = 40;    // 20 deg: the forward cluster's spread on real walks is ~+-10
constexpr int kMedianHalfWidthBins = 90;  // 45 deg: side-steps and backward steps stay out
}  // namespace

MountYawEstimator::MountYawEstimator(std::optional<double> fixed_rad) {
  if (fixed_rad) {
    fixed_ = true;
    yaw_rad_ = angles::wrap_pi(*fixed_rad);
  }
}

double MountYawEstimator::add(const Footfall& f) {
  if (fixed_) return yaw_rad_;
  const double before = previous_heading_rad_;
  const bool had_previous = have_previous_;
  previous_heading_rad_ = f.heading_rad;
  have_previous_ = true;
  if (!had_previous) return yaw_rad_;
  // The walked step, not what the filter corrected while the walker stood (footfall.hpp).
  const Eigen::Vector3d step = f.step - f.rest_position_correction;
  const double turn = angles::wrap_pi(f.heading_rad - f.rest_heading_correction_rad - before);
  if (step.head<2>().norm() < kMinStrideM || std::abs(turn) > kMaxTurnRad) return yaw_rad_;
  // Sensor heading over the stride: halfway between the two stances.
  const double sensor = before + 0.5 * turn;
  const double stride = std::atan2(step.x(), step.y());  // compass: east over north
  const double offset = angles::wrap_two_pi(stride - sensor);
  ++bins_[static_cast<std::size_t>(std::min(kBins - 1, static_cast<int>(offset / kBinRad)))];
  ++used_;
  update_estimate();
  return yaw_rad_;
}

void MountYawEstimator::update_estimate() {
  auto at = [this](int i) { return bins_[static_cast<std::size_t>(((i % kBins) + kBins) % kBins)]; };
  // The densest arc (a circular sliding window).
  std::uint64_t window = 0;
  for (int i = -kModeHalfWidthBins; i <= kModeHalfWidthBins; ++i) window += at(i);
  std::uint64_t best = window;
  int mode = 0;
  for (int c = 1; c < kBins; ++c) {
    window += at(c + kModeHalfWidthBins);
    window -= at(c - kModeHalfWidthBins - 1);
    if (window > best) best = window, mode = c;
  }
  // The median of the strides within +-45 deg of it, interpolated inside its bin.
  std::uint64_t total = 0;
  for (int i = -kMedianHalfWidthBins; i <= kMedianHalfWidthBins; ++i) total += at(mode + i);
  const double half = 0.5 * static_cast<double>(total);
  double below = 0.0;
  for (int i = -kMedianHalfWidthBins; i <= kMedianHalfWidthBins; ++i) {
    const double n = at(mode + i);
    if (below + n >= half && n > 0) {
      const double frac = (half - below) / n;
      yaw_rad_ = angles::wrap_pi((mode + i + frac) * kBinRad);
      return;
    }
    below += n;
  }
}

}  // namespace pdrnav
