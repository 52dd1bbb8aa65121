// heading_deg is the walking direction on every shared sensor (issue 12): the strides of the
// track run along it, whatever the mount; the sensor heading stays in its own column.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "walk_fixture.hpp"

namespace pdrnav::testing {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double wrap180(double d) { return std::remainder(d, 360.0); }

struct Log {
  const char* input;
  const char* sensor;
  double mount_deg;  // roughly what the log's strides show against the sensor's x axis
};

class WalkingHeading : public ::testing::TestWithParam<Log> {};

TEST_P(WalkingHeading, StridesRunAlongTheReportedHeading) {
  const Log g = GetParam();
  const WalkRun run = run_walk(g.input, g.sensor);
  ASSERT_GT(run.track.size(), 30u);
  // Each stride's direction against the mean of the reported heading at its two ends, for
  // straight strides after the estimate has 5 strides to rest on.
  std::vector<double> off;
  for (std::size_t i = 6; i < run.track.size(); ++i) {
    const auto& a = run.track[i - 1];
    const auto& b = run.track[i];
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double turn = wrap180(b.heading_deg - a.heading_deg);
    if (std::hypot(dx, dy) < 0.5 || std::abs(turn) > 10.0) continue;
    off.push_back(wrap180(std::atan2(dx, dy) / kDeg - (a.heading_deg + 0.5 * turn)));
  }
  ASSERT_GE(off.size(), 12u);
  std::nth_element(off.begin(), off.begin() + off.size() / 2, off.end());
  const double median = off[off.size() / 2];
  std::printf("%s: mount yaw %.1f deg from %llu strides; stride direction - heading_deg: median %.2f deg over %zu strides\n",
              g.input, run.summary.mount_yaw_deg, static_cast<unsigned long long>(run.summary.mount_yaw_strides), median,
              off.size());
  // 3 deg: far below what an arrow on a console shows; the x-io loop, all curves, has only
  // about 20 straight strides after the first 5 (LORD and OpenShoe come within 0.4 deg).
  EXPECT_NEAR(median, 0.0, 3.0);
  EXPECT_NEAR(wrap180(run.summary.mount_yaw_deg - g.mount_deg), 0.0, 15.0);
  EXPECT_FALSE(run.summary.mount_yaw_fixed);
}

INSTANTIATE_TEST_SUITE_P(SharedSensors, WalkingHeading,
                         ::testing::Values(Log{"lord-3dm-gx5-25/SensorConnectData_32.csv.gz", "lord-3dm-gx5-25", 160.0},
                                           Log{"openshoe-820hz/OpenShoeDataSet.txt.gz", "openshoe", -100.0},
                                           Log{"xio-ngimu/long_walk.csv.gz", "xio-ngimu", 19.0}));

}  // namespace
}  // namespace pdrnav::testing
