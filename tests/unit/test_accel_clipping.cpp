// The PDR core with an accelerometer range (FilterParameters::accel_saturation_mps2, from a
// profile's accel_range_g): clipped samples are counted, never taken for a still foot even
// when the detector calls them still, and grow the velocity variance.
#include <gtest/gtest.h>

#include <cmath>

#include "pdrnav/core/error_state_filter.hpp"
#include "pdrnav/core/pdr_core.hpp"

namespace pdrnav {
namespace {

constexpr double kG = 9.80665;

// A foot at rest, level, for `seconds` at 200 Hz; returns the core's stats.
PdrStats rest(PdrCore& core, double seconds, double az = kG) {
  ImuSample s;
  s.gyro = Eigen::Vector3d(0.0005, -0.0003, 0.0002);
  for (int k = 0; k < static_cast<int>(seconds * 200); ++k) {
    s.t = k * 0.005;
    s.accel = Eigen::Vector3d(0.01 * ((k % 3) - 1), 0.0, az);
    core.push(s);
  }
  core.finish();
  return core.stats();
}

PdrParameters with_range(double range_mps2) {
  PdrParameters p;
  p.filter.accel_saturation_mps2 = 0.995 * range_mps2;
  return p;
}

TEST(AccelClipping, WithoutARangeNothingIsClipped) {
  PdrCore core;
  const PdrStats s = rest(core, 3.0);
  EXPECT_EQ(s.accel_saturated_samples, 0u);
  EXPECT_GT(s.still_samples, 500u);
}

TEST(AccelClipping, AClippedSampleIsNeverStillEvenWhenTheDetectorSaysSo) {
  // A range just under 1 g: the resting z axis reads at the limit in every sample, which the
  // detector (it sees a quiet, gravity-sized specific force) calls still.
  PdrCore clipped(with_range(1.0 * kG));
  const PdrStats c = rest(clipped, 3.0);
  ASSERT_GT(c.samples_navigated, 500u);
  EXPECT_EQ(c.accel_saturated_samples, c.samples_navigated);
  EXPECT_EQ(c.still_samples, 0u);
  EXPECT_TRUE(clipped.last_decision().still);

  // With room to spare (2 g), the same rest is still throughout.
  PdrCore roomy(with_range(2.0 * kG));
  const PdrStats r = rest(roomy, 3.0);
  EXPECT_EQ(r.accel_saturated_samples, 0u);
  EXPECT_GT(r.still_samples, 500u);
}

TEST(AccelClipping, AClipGrowsTheVelocityVarianceLinearlyInItsLength) {
  // Without the rest's updates (every sample clipped), the velocity variance is the
  // propagation's plus the clip's (sigma * n dt)^2: far beyond an unclipped INS's.
  PdrParameters p = with_range(1.0 * kG);
  PdrCore clipped(p);
  const PdrStats c = rest(clipped, 3.0);
  const double var = clipped.filter().covariance()(ErrorStateFilter::kVel, ErrorStateFilter::kVel);
  const double clip_s = c.samples_navigated * 0.005;
  const double expected = std::pow(p.filter.saturated_accel_sigma_mps2 * clip_s, 2);
  EXPECT_GT(var, 0.99 * expected);
  EXPECT_LT(var, 1.10 * expected);
}

}  // namespace
}  // namespace pdrnav
