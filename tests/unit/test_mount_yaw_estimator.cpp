// MountYawEstimator: the walking direction in the sensor's levelled frame from the strides,
// robust to side-steps, backward steps and turns; and the track's positions never depend on it.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "pdrnav/sdk/angles.hpp"
#include "pdrnav/track/mount_yaw_estimator.hpp"
#include "pdrnav/track/track_builder.hpp"

namespace pdrnav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A walker whose sensor is mounted `mount_deg` off the toe: the sensor heading is the walking
// direction minus the mount yaw. kind: 0 forward, 1 side-step left, 2 backward.
class Walker {
 public:
  explicit Walker(double mount_deg, unsigned seed = 7) : mount_(mount_deg * kDeg), rng_(seed) {}
  Footfall step(double walk_heading_deg, int kind = 0, double length_m = 1.3, double turn_deg = 0.0) {
    std::normal_distribution<double> jitter(0.0, 3.0 * kDeg);  // stride-to-stride scatter
    walk_ = walk_heading_deg * kDeg;
    const double sensor_before = sensor_;
    sensor_ = angles::wrap_two_pi(walk_ - mount_ + turn_deg * kDeg);
    const double mid = sensor_before + 0.5 * angles::wrap_pi(sensor_ - sensor_before);
    double dir = mid + mount_ + jitter(rng_);
    if (kind == 1) dir -= std::numbers::pi / 2;
    if (kind == 2) dir += std::numbers::pi;
    Footfall f;
    f.index = n_++;
    f.t = static_cast<double>(f.index);
    f.step = Eigen::Vector3d(length_m * std::sin(dir), length_m * std::cos(dir), 0.0);
    f.position = last_ + f.step;
    last_ = f.position;
    f.heading_rad = sensor_;
    return f;
  }

 private:
  double mount_, walk_ = 0.0, sensor_ = 0.0;
  Eigen::Vector3d last_ = Eigen::Vector3d::Zero();
  std::uint64_t n_ = 0;
  std::mt19937 rng_;
};

double estimate_deg(double mount_deg, int side_every, int back_every) {
  Walker w(mount_deg);
  MountYawEstimator est;
  double heading = 0.0;
  for (int i = 0; i < 300; ++i) {
    if (i % 40 == 39) heading += 90.0;  // corners: the stride at each turns 90 deg
    const int kind = (side_every && i % side_every == 0) ? 1 : (back_every && i % back_every == 0) ? 2 : 0;
    est.add(w.step(heading, kind, 1.3, i % 40 == 39 ? 90.0 : 0.0));
  }
  return est.yaw_rad() / kDeg;
}

TEST(MountYawEstimator, FindsTheMountOfEverySensorOnTheSharedLogs) {
  // The offsets the shared logs show (LORD ~+160, OpenShoe ~-100, x-IMU ~+19) and the wrap.
  for (double mount : {160.0, -100.0, 19.0, 0.0, 179.0, -179.5}) {
    EXPECT_NEAR(angles::wrap_pi((estimate_deg(mount, 0, 0) - mount) * kDeg) / kDeg, 0.0, 0.8) << mount;
  }
}

TEST(MountYawEstimator, SideStepsAndBackwardStepsDoNotPullIt) {
  // One side-step in 5 and one backward step in 7: a third of the strides are not forward.
  for (double mount : {160.0, -100.0, 19.0})
    EXPECT_NEAR(angles::wrap_pi((estimate_deg(mount, 5, 7) - mount) * kDeg) / kDeg, 0.0, 1.0) << mount;
}

TEST(MountYawEstimator, TurningStridesAndShufflesAreLeftOut) {
  Walker w(30.0);
  MountYawEstimator est;
  est.add(w.step(0.0));
  est.add(w.step(0.0, 0, 1.3, 45.0));  // a turning stride: says nothing
  est.add(w.step(0.0, 0, 0.1));        // a shuffle
  EXPECT_EQ(est.strides_used(), 0u);
  est.add(w.step(0.0));
  EXPECT_EQ(est.strides_used(), 1u);
}

TEST(MountYawEstimator, AFixedMountSkipsTheEstimate) {
  Walker w(160.0);
  MountYawEstimator est(-100.0 * kDeg);
  for (int i = 0; i < 20; ++i) est.add(w.step(0.0));
  EXPECT_TRUE(est.fixed());
  EXPECT_EQ(est.strides_used(), 0u);
  EXPECT_NEAR(est.yaw_rad() / kDeg, -100.0, 1e-12);
}

TEST(MountYawEstimator, TrackPositionsDoNotDependOnTheMountYaw) {
  Walker a(160.0), b(160.0);
  TrackBuilder estimated, fixed(0.0);
  for (int i = 0; i < 50; ++i) {
    const double h = 10.0 * i;
    const TrackPoint& p = estimated.add(a.step(h), 0.1);
    const TrackPoint& q = fixed.add(b.step(h), 0.1);
    EXPECT_EQ(p.position, q.position);
    EXPECT_NEAR(p.sensor_heading_rad, q.sensor_heading_rad, 1e-15);
    EXPECT_NEAR(angles::wrap_pi(p.heading_rad - p.sensor_heading_rad - p.mount_yaw_rad), 0.0, 1e-12);
  }
  EXPECT_NEAR(estimated.mount_yaw().yaw_rad() / kDeg, 160.0, 1.0);
}

}  // namespace
}  // namespace pdrnav
