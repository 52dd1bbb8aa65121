// WalkerNavigator, the per-walker unit of `pdrnav run` and `pdrnav live`: the operator's
// commands act on the track as documented, and plugin files can be made per walker.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "pdrnav/aiding/heading_aid_loader.hpp"
#include "pdrnav/common/error.hpp"
#include "pdrnav/config/run_config.hpp"
#include "pdrnav/io/imu_log_reader.hpp"
#include "pdrnav/io/sensor_profile_locator.hpp"
#include "pdrnav/pipeline/walker_navigator.hpp"
#include "pdrnav/sdk/angles.hpp"

namespace pdrnav {
namespace {

const std::string kWalk = std::string(PDRNAV_TEST_DATA_DIR) + "/lord-3dm-gx5-25/SensorConnectData_32.csv.gz";

std::vector<ImuSample> walk() {
  ImuLogReader reader(kWalk, load_sensor_profile("lord-3dm-gx5-25"));
  std::vector<ImuSample> v;
  for (ImuSample s; reader.next(s);) v.push_back(s);
  return v;
}

WalkerOptions pdr_only() {
  WalkerOptions o;
  o.config = load_run_config(std::string(PDRNAV_CONFIG_DIR) + "/pdr-only.yaml");
  o.profile = load_sensor_profile("lord-3dm-gx5-25");
  return o;
}

// Points of a whole walk, with `command` called once, before the sample at `at`.
std::vector<TrackPoint> navigate(const std::vector<ImuSample>& samples, std::size_t at,
                                 const std::function<void(WalkerNavigator&)>& command) {
  WalkerNavigator nav(pdr_only());
  std::vector<TrackPoint> points;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (i == at && command) command(nav);
    if (const TrackPoint* p = nav.push(samples[i])) points.push_back(*p);
  }
  if (const TrackPoint* p = nav.finish()) points.push_back(*p);
  return points;
}

std::size_t first_after(const std::vector<TrackPoint>& pts, double t) {
  std::size_t i = 0;
  while (i < pts.size() && pts[i].t < t) ++i;
  return i;
}

TEST(WalkerNavigator, MarkPositionMovesTheRestOfTheTrackByTheFix) {
  const auto samples = walk();
  const auto plain = navigate(samples, 0, nullptr);
  const std::size_t at = samples.size() / 2;
  const auto marked = navigate(samples, at, [](WalkerNavigator& n) { n.mark_position({10.0, -5.0, 0.0}); });
  ASSERT_EQ(plain.size(), marked.size());
  const std::size_t k = first_after(plain, samples[at].t);
  ASSERT_GT(k, 1u);
  // Before: untouched. After: the marked point plus the same steps.
  EXPECT_EQ(marked[k - 1].position, plain[k - 1].position);
  const Eigen::Vector3d shift = Eigen::Vector3d(10.0, -5.0, 0.0) - plain[k - 1].position;
  for (std::size_t i = k; i < plain.size(); ++i) EXPECT_NEAR((marked[i].position - plain[i].position - shift).norm(), 0.0, 1e-9);
}

TEST(WalkerNavigator, SetHeadingTurnsTheFollowingStepsToTheGivenWalkingDirection) {
  const auto samples = walk();
  const auto plain = navigate(samples, 0, nullptr);
  const std::size_t at = samples.size() / 3;
  const std::size_t k = first_after(plain, samples[at].t);
  const double wanted = plain[k].heading_rad + 0.5;  // the operator says: 0.5 rad more to the right
  const auto turned = navigate(samples, at, [wanted](WalkerNavigator& n) { n.set_heading(wanted); });
  ASSERT_EQ(plain.size(), turned.size());
  EXPECT_NEAR(angles::wrap_pi(turned[k].heading_rad - wanted), 0.0, 0.02);  // mount yaw moves a little
  for (std::size_t i = k + 1; i < plain.size(); ++i)
    EXPECT_NEAR(angles::wrap_pi(turned[i].heading_rad - plain[i].heading_rad - 0.5), 0.0, 0.03) << i;
  EXPECT_NEAR(turned.back().step_length_m, plain.back().step_length_m, 1e-9);  // lengths unchanged
}

TEST(WalkerNavigator, ResetRestartsTheCoreAndTheTrackGoesOnFromItsLastPoint) {
  const auto samples = walk();
  const std::size_t at = samples.size() / 2;
  WalkerNavigator nav(pdr_only());
  std::vector<TrackPoint> pts;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (i == at) nav.reset();
    if (const TrackPoint* p = nav.push(samples[i])) pts.push_back(*p);
  }
  const std::size_t k = first_after(pts, samples[at].t);
  ASSERT_GT(k, 0u);
  ASSERT_LT(k + 5, pts.size()) << "no footfall after the reset: the new core never aligned";
  // No jump: the first step after the reset is a step, not a return to the origin.
  EXPECT_LT((pts[k].position - pts[k - 1].position).head<2>().norm(), 2.0);
  EXPECT_GT(nav.track().distance_m(), 50.0);  // the distance goes on (about 80 m in all)
  EXPECT_EQ(nav.footfalls(), pts.size());
}

TEST(WalkerNavigator, AContextCommandWithoutAidingIsRefused) {
  WalkerNavigator nav(pdr_only());
  EXPECT_THROW(nav.request_context("indoor"), ConfigError);
}

TEST(WalkerNavigator, PluginFilesAreTaggedPerWalker) {
  EXPECT_EQ(tagged_file_path("/d/mag-calibration.yaml", "red"), "/d/mag-calibration.red.yaml");
  EXPECT_EQ(tagged_file_path("cal", "red"), "cal.red");
  EXPECT_EQ(tagged_file_path("/d/mag-calibration.yaml", ""), "/d/mag-calibration.yaml");
  WalkerOptions o = pdr_only();
  o.config = load_run_config(std::string(PDRNAV_CONFIG_DIR) + "/auto.yaml");
  o.plugin_file_tag = "red";
  const RunSummary s = WalkerNavigator(o).summary();
  ASSERT_FALSE(s.plugin_files.empty());
  EXPECT_NE(s.plugin_files.front().second.find("mag-calibration.red.yaml"), std::string::npos) << s.plugin_files.front().second;
}

}  // namespace
}  // namespace pdrnav
