#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "pdrnav/common/json_writer.hpp"
#include "pdrnav/eval/report.hpp"
#include "pdrnav/eval/scoring.hpp"

using namespace pdrnav::eval;

namespace {

constexpr double kTol = 1e-9;

// 16 strides on a floor grid: 8 x 1 m east, then 5 x 1 m north, then 2 x 1 m west. Stride i
// ends at t = 2 + 1.1 i. Distance walked 15 m; the first stride >= 5 m from the start is 5.
std::vector<GcpStride> walk() {
  std::vector<GcpStride> g;
  double x = 0.0;
  double y = 0.0;
  for (int i = 0; i < 16; ++i) {
    if (i >= 1 && i <= 8) x += 1.0;
    if (i >= 9 && i <= 13) y += 1.0;
    if (i >= 14) x -= 1.0;
    g.push_back({i, 2.0 + 1.1 * i, x, y});
  }
  return g;
}

// The GCPs as the navigation frame would see them: p = R(deg) * M * g + offset.
std::vector<TrackRow> track_from(const std::vector<GcpStride>& g, double deg, bool mirror,
                                   double ox = 0.0, double oy = 0.0) {
  const double a = deg * std::numbers::pi / 180.0;
  std::vector<TrackRow> track;
  for (const auto& s : g) {
    const double gy = mirror ? -s.y : s.y;
    track.push_back({s.t, std::cos(a) * s.x - std::sin(a) * gy + ox,
                     std::sin(a) * s.x + std::cos(a) * gy + oy, 0.0, 0.0});
  }
  return track;
}

}  // namespace

TEST(GcpScoring, PureRotationHasZeroError) {
  const auto g = walk();
  const auto s = score_gcp(track_from(g, 37.0, false), g);
  EXPECT_EQ(s.strides, 16u);
  EXPECT_EQ(s.missed, 0u);
  EXPECT_EQ(s.footfalls, 16u);
  EXPECT_NEAR(s.distance_m, 15.0, kTol);
  EXPECT_NEAR(s.mean_m, 0.0, kTol);
  EXPECT_NEAR(s.max_m, 0.0, kTol);
  EXPECT_NEAR(s.final_m, 0.0, kTol);
  EXPECT_FALSE(s.mirrored);
  EXPECT_NEAR(s.rotation_deg, 37.0, kTol);
  EXPECT_EQ(s.anchor_stride, 5);
  ASSERT_EQ(s.per_stride.size(), 16u);
  for (std::size_t i = 0; i < g.size(); ++i) EXPECT_EQ(s.per_stride[i].footfall, (long long)i);
}

TEST(GcpScoring, MirrorIsDetected) {
  const auto g = walk();
  const auto s = score_gcp(track_from(g, -120.0, true), g);
  EXPECT_TRUE(s.mirrored);
  EXPECT_NEAR(s.rotation_deg, -120.0, kTol);
  EXPECT_NEAR(s.max_m, 0.0, kTol);
}

TEST(GcpScoring, StraightWalkIsNotCalledMirrored) {
  std::vector<GcpStride> g;
  for (int i = 0; i < 10; ++i) g.push_back({i, 1.0 + i, 0.7 * i, 0.0});
  for (const double deg : {13.0, 37.0, 101.0, -64.0}) {
    const auto s = score_gcp(track_from(g, deg, false), g);
    EXPECT_FALSE(s.mirrored) << deg;
    EXPECT_NEAR(s.rotation_deg, deg, kTol);
  }
}

TEST(GcpScoring, RotationIsWrappedToPlusMinus180) {
  const auto g = walk();
  EXPECT_NEAR(score_gcp(track_from(g, 190.0, false), g).rotation_deg, -170.0, kTol);
  EXPECT_NEAR(score_gcp(track_from(g, 180.0, false), g).rotation_deg, 180.0, kTol);
}

TEST(GcpScoring, TrackStartOffsetIsRemoved) {
  const auto g = walk();
  const auto s = score_gcp(track_from(g, 37.0, false, 5.0, -2.0), g);
  EXPECT_NEAR(s.max_m, 0.0, kTol);
  EXPECT_NEAR(s.rotation_deg, 37.0, kTol);
}

TEST(GcpScoring, GcpStartOffsetIsRemoved) {
  auto g = walk();
  const auto track = track_from(g, 37.0, false);
  for (auto& s : g) {
    s.x += 100.0;
    s.y -= 50.0;
  }
  EXPECT_NEAR(score_gcp(track, g).max_m, 0.0, kTol);
}

TEST(GcpScoring, PerturbedStrideCostsExactlyItsOffset) {
  const auto g = walk();
  auto track = track_from(g, 37.0, false);
  track[10].x += 0.3;  // neither the start, the anchor (5) nor the last stride
  track[10].y -= 0.4;
  const auto s = score_gcp(track, g);
  EXPECT_NEAR(s.per_stride[10].error_m, 0.5, kTol);
  EXPECT_NEAR(s.max_m, 0.5, kTol);
  EXPECT_NEAR(s.mean_m, 0.5 / 16.0, kTol);
  EXPECT_NEAR(s.final_m, 0.0, kTol);
  EXPECT_NEAR(s.max_pct, 100.0 * 0.5 / 15.0, kTol);
  EXPECT_NEAR(s.mean_pct, 100.0 * 0.5 / 16.0 / 15.0, kTol);
  EXPECT_NEAR(s.rotation_deg, 37.0, kTol);
}

TEST(GcpScoring, FinalErrorIsTheLastStride) {
  const auto g = walk();
  auto track = track_from(g, 37.0, false);
  track.back().x += 1.2;
  const auto s = score_gcp(track, g);
  EXPECT_NEAR(s.final_m, 1.2, kTol);
  EXPECT_NEAR(s.final_pct, 100.0 * 1.2 / 15.0, kTol);
}

TEST(GcpScoring, RotationComesFromTheAnchorStride) {
  const auto g = walk();
  auto track = track_from(g, 0.0, false);
  // Move the anchor (5, 0) to (5, 5): the alignment must rotate the GCPs by 45 deg, and the
  // anchor itself then carries only its length error.
  track[5].y += 5.0;
  const auto s = score_gcp(track, g);
  EXPECT_EQ(s.anchor_stride, 5);
  EXPECT_NEAR(s.rotation_deg, 45.0, kTol);
  EXPECT_NEAR(s.per_stride[5].error_m, std::sqrt(50.0) - 5.0, kTol);
}

TEST(GcpScoring, AnchorFallsBackToTheFarthestStride) {
  std::vector<GcpStride> g;
  for (int i = 0; i < 5; ++i) g.push_back({i, 1.0 + i, 0.9 * i, 0.0});  // never reaches 5 m
  g.push_back({5, 6.0, 3.0, 1.0});
  const auto s = score_gcp(track_from(g, 37.0, false), g);
  EXPECT_EQ(s.anchor_stride, 4);  // (3.6, 0) is farther than (3, 1)
  EXPECT_NEAR(s.max_m, 0.0, kTol);
}

TEST(GcpScoring, MissedStrideIsScoredAgainstTheInterpolatedTrack) {
  const auto g = walk();
  auto track = track_from(g, 37.0, false);
  track.erase(track.begin() + 8);  // the corner at (8, 0)
  const auto s = score_gcp(track, g);
  EXPECT_EQ(s.missed, 1u);
  ASSERT_EQ(s.missed_strides.size(), 1u);
  EXPECT_EQ(s.missed_strides[0], 8);
  EXPECT_TRUE(s.per_stride[8].missed);
  EXPECT_EQ(s.per_stride[8].footfall, -1);
  EXPECT_EQ(s.per_stride[9].footfall, 8);
  // Equal time steps: the track at stride 8's time is the midpoint of (7, 0) and (8, 1).
  const double expected = std::hypot(8.0 - 7.5, 0.0 - 0.5);
  EXPECT_NEAR(s.per_stride[8].error_m, expected, kTol);
  EXPECT_NEAR(s.max_m, expected, kTol);
  EXPECT_NEAR(s.mean_m, expected / 16.0, kTol);
}

TEST(GcpScoring, MissedStrideOnAStraightIsFree) {
  const auto g = walk();
  auto track = track_from(g, 37.0, false);
  track.erase(track.begin() + 3);
  const auto s = score_gcp(track, g);
  EXPECT_EQ(s.missed, 1u);
  EXPECT_NEAR(s.per_stride[3].error_m, 0.0, kTol);
}

TEST(GcpScoring, MissedAtTheEndsUsesTheNearestFootfall) {
  const auto g = walk();
  auto track = track_from(g, 37.0, false);
  track.pop_back();  // the walk's last stance was never detected
  const auto s = score_gcp(track, g);
  EXPECT_EQ(s.missed, 1u);
  EXPECT_EQ(s.missed_strides[0], 15);
  EXPECT_NEAR(s.final_m, 1.0, kTol);  // the track stops one 1 m stride short
}

TEST(GcpScoring, MatchToleranceDecidesMissed) {
  const auto g = walk();
  auto track = track_from(g, 37.0, false);
  track[4].t += 0.2;
  track[6].t -= 0.3;
  const auto s = score_gcp(track, g);  // default 0.25 s
  EXPECT_EQ(s.missed, 1u);
  EXPECT_EQ(s.missed_strides[0], 6);
  EXPECT_NEAR(s.per_stride[4].error_m, 0.0, kTol);  // matched: the footfall's own position

  GcpOptions wide;
  wide.match_tolerance_s = 0.35;
  EXPECT_EQ(score_gcp(track, g, wide).missed, 0u);
}

TEST(GcpScoring, SpuriousFootfallsAreIgnored) {
  const auto g = walk();
  auto track = track_from(g, 37.0, false);
  // A false stance detection half-way between two strides, far off the path.
  track.insert(track.begin() + 3, TrackRow{g[2].t + 0.55, 50.0, 50.0, 0.0, 0.0});
  const auto s = score_gcp(track, g);
  EXPECT_EQ(s.missed, 0u);
  EXPECT_EQ(s.footfalls, 17u);
  EXPECT_NEAR(s.max_m, 0.0, kTol);
}

TEST(GcpScoring, RejectsUnusableInput) {
  const auto g = walk();
  EXPECT_THROW(score_gcp({}, g), std::invalid_argument);
  EXPECT_THROW(score_gcp(track_from(g, 0.0, false), {g.front()}), std::invalid_argument);
  std::vector<GcpStride> still = {{0, 1.0, 0.0, 0.0}, {1, 2.0, 0.0, 0.0}};
  EXPECT_THROW(score_gcp(track_from(g, 0.0, false), still), std::invalid_argument);
  auto backwards = track_from(g, 0.0, false);
  std::swap(backwards[2].t, backwards[3].t);
  EXPECT_THROW(score_gcp(backwards, g), std::invalid_argument);
}

TEST(GcpScoring, JsonCarriesEveryKey) {
  const auto g = walk();
  auto track = track_from(g, 37.0, false);
  track.erase(track.begin() + 8);
  const std::string json = to_json(score_gcp(track, g));
  EXPECT_EQ(json.front(), '{');
  EXPECT_EQ(json.back(), '}');
  for (const char* key : {"\"mode\":\"gcp\"", "\"strides\":16", "\"missed\":1",
                          "\"missed_strides\":[8]", "\"footfalls\":15", "\"distance_m\":15",
                          "\"mean_m\":", "\"max_m\":", "\"final_m\":", "\"mean_pct\":",
                          "\"max_pct\":", "\"final_pct\":", "\"mirrored\":false",
                          "\"rotation_deg\":", "\"anchor_stride\":5"}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
  }
  EXPECT_EQ(json.find('\n'), std::string::npos);
}

TEST(GcpScoring, TableListsMissedStrides) {
  const auto g = walk();
  auto track = track_from(g, 37.0, false);
  track.erase(track.begin() + 8);
  const std::string table = format_table(score_gcp(track, g));
  EXPECT_NE(table.find("missed strides"), std::string::npos) << table;
  EXPECT_NE(table.find("mean error"), std::string::npos);
  EXPECT_NE(table.find("% of distance"), std::string::npos);
  EXPECT_NE(table.find("15.000"), std::string::npos);
}

TEST(LoopScoring, EndToStart) {
  // A 10 m square that ends 0.5 m from where it started.
  const std::vector<TrackRow> track = {
      {1, 10, 0, 0, 90}, {2, 10, 10, 0, 0}, {3, 0, 10, 0, 270}, {4, 0.3, 0.4, 0, 180}};
  const auto s = score_loop(track);
  EXPECT_EQ(s.footfalls, 4u);
  const double distance = 30.0 + std::hypot(0.3, 9.6);
  EXPECT_NEAR(s.distance_m, distance, kTol);
  EXPECT_NEAR(s.end_to_start_m, 0.5, kTol);
  EXPECT_NEAR(s.end_to_start_pct, 100.0 * 0.5 / distance, kTol);
  EXPECT_EQ(to_json(s).rfind("{\"format_version\":1,\"pdrnav_version\":", 0), 0u) << to_json(s);
  EXPECT_NE(to_json(s).find("\"command\":\"evaluate\",\"mode\":\"loop\",\"footfalls\":4,"), std::string::npos) << to_json(s);
}

TEST(LoopScoring, IgnoresHeight) {
  const std::vector<TrackRow> track = {{1, 3, 4, 2.5, 0}, {2, 0, 0, 3.0, 0}};
  const auto s = score_loop(track);
  EXPECT_NEAR(s.distance_m, 10.0, kTol);
  EXPECT_NEAR(s.end_to_start_m, 0.0, kTol);
}

TEST(LoopScoring, TrackThatNeverMovedHasNoPercentage) {
  const auto s = score_loop({});
  EXPECT_EQ(s.footfalls, 0u);
  EXPECT_EQ(s.distance_m, 0.0);
  EXPECT_EQ(s.end_to_start_m, 0.0);
  EXPECT_TRUE(std::isnan(s.end_to_start_pct));
  EXPECT_NE(to_json(s).find("\"end_to_start_pct\":null"), std::string::npos) << to_json(s);
}
