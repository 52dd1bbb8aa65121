// Reading and scoring against `pdrnav simulate` truth (truth.csv, footfalls.csv, meta.json) on
// small synthetic walks.
#include <gtest/gtest.h>

#include "input_error_expectations.hpp"
#include "scratch_dir_test.hpp"
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "pdrnav/common/error.hpp"
#include "pdrnav/eval/report.hpp"
#include "pdrnav/eval/sim_truth.hpp"
#include "pdrnav/eval/truth_scoring.hpp"

using namespace pdrnav::eval;
using pdrnav::InputError;

namespace {

namespace fs = std::filesystem;

constexpr double kTol = 1e-9;
constexpr double kDeg = std::numbers::pi / 180.0;

// The walk: 1 m/s east for 10 s (outdoor), then north for 6 s (indoor); truth at 100 Hz,
// a stance ending every whole second.
struct Pose {
  double x, y, heading_deg;
  const char* context;
};
Pose walk_at(double t) {
  if (t <= 10.0) return {t, 0.0, 90.0, "outdoor"};
  return {10.0, t - 10.0, 0.0, "indoor"};
}

std::string truth_csv() {
  std::string s = "t,x,y,z,heading_deg,stance,context\n";
  char line[160];
  for (int k = 0; k <= 1600; ++k) {
    const double t = k / 100.0;
    const Pose p = walk_at(t);
    std::snprintf(line, sizeof line, "%.2f,%.17g,%.17g,0,%.17g,%d,%s\n", t, p.x, p.y,
                  p.heading_deg, k % 100 < 30 ? 1 : 0, p.context);
    s += line;
  }
  return s;
}

std::string footfalls_csv() {
  std::string s = "index,t,x,y,z,heading_deg,context\n";
  for (int i = 1; i <= 16; ++i) {
    const Pose p = walk_at(i);
    s += std::to_string(i - 1) + "," + std::to_string(i) + "," + std::to_string(p.x) + "," +
         std::to_string(p.y) + ",0," + std::to_string(p.heading_deg) + "," + p.context + "\n";
  }
  return s;
}

// A track with a footfall every whole second: the truth rotated counter-clockwise by `deg`
// (the heading turned with it), then `heading_offset` added (its sign flipped indoors).
std::vector<TrackRow> track(double deg, double heading_offset = 0.0, double dz = 0.0) {
  std::vector<TrackRow> rows;
  const double c = std::cos(deg * kDeg);
  const double s = std::sin(deg * kDeg);
  for (int i = 1; i <= 16; ++i) {
    const Pose p = walk_at(i);
    const double offset = i <= 10 ? heading_offset : -heading_offset;
    double h = std::fmod(p.heading_deg - deg + offset + 720.0, 360.0);
    rows.push_back({static_cast<double>(i), c * p.x - s * p.y, s * p.x + c * p.y, dz, h});
  }
  return rows;
}

class EvalTruth : public pdrnav::testing::ScratchDirTest {
 protected:

  std::string write_sim() {
    write("truth.csv", truth_csv());
    write("footfalls.csv", footfalls_csv());
    return dir_.string();
  }

};

using pdrnav::testing::expect_input_error;

const ContextScore& context(const TruthScore& s, const std::string& name) {
  for (const auto& c : s.contexts) {
    if (c.name == name) return c;
  }
  throw std::out_of_range("no context " + name);
}

}  // namespace

TEST_F(EvalTruth, TruthReaderStreamsRows) {
  const auto path = write("truth.csv",
                          "context,stance,heading_deg,z,y,x,t,extra\r\n"
                          "outdoor,1,359.5,0.1,2,1,0.005,a\r\n"
                          "\r\n"
                          "tunnel,0,+3,-0.2,4,3,0.010,b\r\n");
  TruthReader reader(path);
  TruthSample s;
  ASSERT_TRUE(reader.next(s));
  EXPECT_DOUBLE_EQ(s.t, 0.005);
  EXPECT_DOUBLE_EQ(s.x, 1.0);
  EXPECT_DOUBLE_EQ(s.y, 2.0);
  EXPECT_DOUBLE_EQ(s.z, 0.1);
  EXPECT_DOUBLE_EQ(s.heading_deg, 359.5);
  EXPECT_TRUE(s.stance);
  EXPECT_EQ(s.context, "outdoor");
  ASSERT_TRUE(reader.next(s));
  EXPECT_EQ(reader.line(), 4u);
  EXPECT_FALSE(s.stance);
  EXPECT_EQ(s.context, "tunnel");
  EXPECT_FALSE(reader.next(s));
}

TEST_F(EvalTruth, SampleTruthInterpolatesAndUnwrapsHeading) {
  const auto path = write("truth.csv",
                          "t,x,y,z,heading_deg,stance,context\n"
                          "1,0,0,0,350,1,outdoor\n"
                          "2,3,4,1,10,0,indoor\n"
                          "3,3,8,1,20,0,indoor\n");
  const auto p = sample_truth(path, {1.0, 1.25, 1.5, 2.0, 2.75, 3.0});
  ASSERT_EQ(p.size(), 6u);
  EXPECT_NEAR(p[0].heading_deg, 350.0, kTol);
  EXPECT_EQ(p[0].context, "outdoor");
  EXPECT_NEAR(p[1].x, 0.75, kTol);
  EXPECT_NEAR(p[1].y, 1.0, kTol);
  EXPECT_NEAR(p[1].z, 0.25, kTol);
  EXPECT_NEAR(p[1].heading_deg, 355.0, kTol);  // the short way round, not via 180
  EXPECT_NEAR(p[1].path_m, 1.25, kTol);
  EXPECT_EQ(p[1].context, "outdoor");
  EXPECT_NEAR(p[2].heading_deg, 0.0, kTol);
  EXPECT_EQ(p[2].context, "outdoor");  // a tie goes to the earlier sample
  EXPECT_NEAR(p[3].path_m, 5.0, kTol);
  EXPECT_EQ(p[3].context, "indoor");
  EXPECT_NEAR(p[4].y, 7.0, kTol);
  EXPECT_NEAR(p[4].heading_deg, 17.5, kTol);
  EXPECT_NEAR(p[4].path_m, 8.0, kTol);
  EXPECT_NEAR(p[5].path_m, 9.0, kTol);

  // Only a single sample: a time exactly on it works.
  const auto one = write("one.csv", "t,x,y,z,heading_deg,stance,context\n5,1,2,3,4,1,x\n");
  ASSERT_EQ(sample_truth(one, {5.0}).size(), 1u);

  // A track CSV rounds times to 0.1 ms: a last footfall that far past the last sample is it.
  const auto rounded = sample_truth(path, {3.00005});
  ASSERT_EQ(rounded.size(), 1u);
  EXPECT_NEAR(rounded[0].y, 8.0, kTol);
  EXPECT_NEAR(rounded[0].path_m, 9.0, kTol);
  EXPECT_EQ(rounded[0].context, "indoor");
  expect_input_error([&] { sample_truth(path, {3.0002}); }, path, 0, "before the track's footfall at t=3.0002 s");

  expect_input_error([&] { sample_truth(path, {0.5}); }, path, 0, "starts at t=1 s");
  expect_input_error([&] { sample_truth(path, {1.0, 3.5}); }, path, 0,
                     "ends at t=3 s, before the track's footfall at t=3.5 s");
  EXPECT_THROW(sample_truth(path, {2.0, 1.5}), std::invalid_argument);
  const auto empty = write("empty.csv", "t,x,y,z,heading_deg,stance,context\n");
  expect_input_error([&] { sample_truth(empty, {}); }, empty, 0, "no samples");
}

TEST_F(EvalTruth, TruthBadInput) {
  const std::string head = "t,x,y,z,heading_deg,stance,context\n";
  const auto missing = write("a.csv", "t,x,y,z,heading_deg,context\n0,0,0,0,0,x\n");
  expect_input_error([&] { TruthReader r(missing); }, missing, 1, "missing column 'stance'");
  const auto stance = write("b.csv", head + "0,0,0,0,0,1,x\n0.01,0,0,0,0,2,x\n");
  expect_input_error([&] { sample_truth(stance, {}); }, stance, 3, "'stance': must be 0 or 1");
  const auto frac = write("c.csv", head + "0,0,0,0,0,0.5,x\n");
  expect_input_error([&] { sample_truth(frac, {}); }, frac, 2, "'0.5' is not an integer");
  const auto ctx = write("d.csv", head + "0,0,0,0,0,1,x\n0.01,0,0,0,0,1, \n");
  expect_input_error([&] { sample_truth(ctx, {}); }, ctx, 3, "column 'context': empty cell");
  const auto back = write("e.csv", head + "0,0,0,0,0,1,x\n\n0.01,0,0,0,0,1,x\n0.01,0,0,0,0,1,x\n");
  expect_input_error([&] { sample_truth(back, {}); }, back, 5, "time does not increase");
  const auto nan = write("f.csv", head + "0,0,nan,0,0,1,x\n");
  expect_input_error([&] { sample_truth(nan, {}); }, nan, 2, "column 'y': 'nan' is not a finite");
  const auto fields = write("g.csv", head + "0,0,0,0,0,1\n");
  expect_input_error([&] { sample_truth(fields, {}); }, fields, 2, "6 fields, the header has 7");
}

TEST_F(EvalTruth, FootfallsFile) {
  const auto path = write("footfalls.csv", footfalls_csv());
  const auto f = read_sim_footfalls_csv(path);
  ASSERT_EQ(f.size(), 16u);
  EXPECT_EQ(f[0].index, 0);
  EXPECT_DOUBLE_EQ(f[0].t, 1.0);
  EXPECT_EQ(f[0].context, "outdoor");
  EXPECT_DOUBLE_EQ(f[15].y, 6.0);
  EXPECT_EQ(f[15].context, "indoor");
  // A file from before the anomaly columns: no anomaly truth.
  EXPECT_TRUE(std::isnan(f[0].anomaly_uT));
  EXPECT_TRUE(std::isnan(f[15].anomaly_heading_deg));

  const std::string head = "index,t,x,y,z,heading_deg,context\n";
  EXPECT_TRUE(read_sim_footfalls_csv(write("none.csv", head)).empty());
  const auto missing = write("a.csv", "index,t,x,y,z,context\n");
  expect_input_error([&] { read_sim_footfalls_csv(missing); }, missing, 1,
                     "missing column 'heading_deg'");
  const auto index = write("b.csv", head + "0,1,0,0,0,0,x\n0,2,0,0,0,0,x\n");
  expect_input_error([&] { read_sim_footfalls_csv(index); }, index, 3, "index does not increase");
  const auto time = write("c.csv", head + "0,1,0,0,0,0,x\n1,1,0,0,0,0,x\n");
  expect_input_error([&] { read_sim_footfalls_csv(time); }, time, 3, "time does not increase");
  const auto text = write("d.csv", head + "0,1,0,0,0,north,x\n");
  expect_input_error([&] { read_sim_footfalls_csv(text); }, text, 2,
                     "column 'heading_deg': 'north' is not a number");
}

TEST_F(EvalTruth, FootfallsAnomalyColumns) {
  // As `pdrnav simulate` writes them; by name, so their position does not matter.
  const auto path = write("footfalls.csv",
                          "index,t,x,y,z,heading_deg,context,anomaly_uT,anomaly_heading_deg\n"
                          "0,1,0,0,0,90,outdoor,0.0000,0.0000\n"
                          "1,2,1,0,0,90,outdoor,12.5,180\n");
  const auto f = read_sim_footfalls_csv(path);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].anomaly_uT, 0.0);
  EXPECT_EQ(f[0].anomaly_heading_deg, 0.0);
  EXPECT_DOUBLE_EQ(f[1].anomaly_uT, 12.5);
  EXPECT_DOUBLE_EQ(f[1].anomaly_heading_deg, 180.0);
  const auto moved = read_sim_footfalls_csv(
      write("moved.csv", "anomaly_heading_deg,index,t,x,y,z,heading_deg,anomaly_uT,context\n3.5,0,1,0,0,0,0,2,x\n"));
  ASSERT_EQ(moved.size(), 1u);
  EXPECT_DOUBLE_EQ(moved[0].anomaly_uT, 2.0);
  EXPECT_DOUBLE_EQ(moved[0].anomaly_heading_deg, 3.5);

  const std::string head = "index,t,x,y,z,heading_deg,context,anomaly_uT,anomaly_heading_deg\n";
  const auto alone = write("a.csv", "index,t,x,y,z,heading_deg,context,anomaly_uT\n0,1,0,0,0,0,x,1\n");
  expect_input_error([&] { read_sim_footfalls_csv(alone); }, alone, 1,
                     "missing column 'anomaly_heading_deg'");
  const auto other = write("b.csv", "index,t,x,y,z,heading_deg,context,anomaly_heading_deg\n0,1,0,0,0,0,x,1\n");
  expect_input_error([&] { read_sim_footfalls_csv(other); }, other, 1, "missing column 'anomaly_uT'");
  const auto negative = write("c.csv", head + "0,1,0,0,0,0,x,1,2\n1,2,0,0,0,0,x,-0.5,2\n");
  expect_input_error([&] { read_sim_footfalls_csv(negative); }, negative, 3, "column 'anomaly_uT': negative");
  const auto wide = write("d.csv", head + "0,1,0,0,0,0,x,1,180.5\n");
  expect_input_error([&] { read_sim_footfalls_csv(wide); }, wide, 2,
                     "column 'anomaly_heading_deg': outside [0, 180]");
  const auto empty = write("e.csv", head + "0,1,0,0,0,0,x,,2\n");
  expect_input_error([&] { read_sim_footfalls_csv(empty); }, empty, 2, "column 'anomaly_uT'");
  const auto nan = write("f.csv", head + "0,1,0,0,0,0,x,1,nan\n");
  expect_input_error([&] { read_sim_footfalls_csv(nan); }, nan, 2,
                     "column 'anomaly_heading_deg': 'nan' is not a finite");
}

TEST_F(EvalTruth, SeedIsReadMinimally) {
  EXPECT_EQ(read_sim_seed(write("a.json", "{\"scenario\":\"x.yaml\",\"seed\" : 42,\"n\":1}")), 42u);
  EXPECT_EQ(read_sim_seed(write("b.json", "{\"seed\":\n18446744073709551615}")),
            18446744073709551615ull);
  EXPECT_FALSE(read_sim_seed(write("c.json", "{\"seed\":\"abc\"}")));
  EXPECT_FALSE(read_sim_seed(write("d.json", "{\"seed\":1.5}")));
  EXPECT_FALSE(read_sim_seed(write("e.json", "{\"rate_hz\":200}")));
  EXPECT_FALSE(read_sim_seed((dir_ / "absent.json").string()));
}

TEST_F(EvalTruth, TrackEqualToTruthHasZeroError) {
  const auto s = score_truth(track(0.0), write_sim());
  EXPECT_EQ(s.footfalls, 16u);
  EXPECT_EQ(s.truth_footfalls, 16u);
  EXPECT_EQ(s.matched, 16u);
  EXPECT_EQ(s.missed, 0u);
  EXPECT_EQ(s.extra, 0u);
  EXPECT_NEAR(s.match_mean_abs_dt_s, 0.0, kTol);
  EXPECT_NEAR(s.distance_m, 16.0, 1e-9);
  EXPECT_NEAR(s.mean_m, 0.0, kTol);
  EXPECT_NEAR(s.max_m, 0.0, kTol);
  EXPECT_NEAR(s.final_m, 0.0, kTol);
  EXPECT_NEAR(s.final_pct, 0.0, kTol);
  EXPECT_NEAR(s.vertical_max_m, 0.0, kTol);
  EXPECT_NEAR(s.heading_max_deg, 0.0, kTol);
  EXPECT_FALSE(s.aligned);
  EXPECT_EQ(s.rotation_deg, 0.0);
  EXPECT_EQ(s.anchor_footfall, -1);
  ASSERT_EQ(s.per_footfall.size(), 16u);
  for (std::size_t i = 0; i < 16; ++i) {
    EXPECT_EQ(s.per_footfall[i].truth_footfall, static_cast<long long>(i));
  }
}

TEST_F(EvalTruth, RotatedTrackWithoutAlignmentCostsTheChord) {
  const auto s = score_truth(track(10.0), write_sim());
  // Rotating a point at distance r from the start by 10 deg moves it 2 r sin(5 deg).
  const double chord = 2.0 * std::sin(5.0 * kDeg);
  double sum = 0.0;
  for (int i = 1; i <= 16; ++i) {
    const Pose p = walk_at(i);
    const double r = std::hypot(p.x, p.y);
    EXPECT_NEAR(s.per_footfall[i - 1].horizontal_m, chord * r, 1e-9) << i;
    sum += chord * r;
  }
  EXPECT_NEAR(s.mean_m, sum / 16.0, 1e-9);
  EXPECT_NEAR(s.max_m, chord * std::hypot(10.0, 6.0), 1e-9);
  EXPECT_NEAR(s.final_m, chord * std::hypot(10.0, 6.0), 1e-9);
  EXPECT_NEAR(s.final_pct, 100.0 * s.final_m / 16.0, 1e-9);
  // The heading turned with the track.
  EXPECT_NEAR(s.heading_mean_deg, -10.0, 1e-9);
  EXPECT_NEAR(s.heading_rms_deg, 10.0, 1e-9);
  EXPECT_FALSE(s.aligned);
}

TEST_F(EvalTruth, AlignmentRecoversARotatedTrack) {
  const auto dir = write_sim();
  TruthOptions options;
  options.align_min_distance_m = 5.0;
  for (const double deg : {10.0, -75.0, 170.0}) {
    SCOPED_TRACE(deg);
    const auto s = score_truth(track(deg), dir, options);
    EXPECT_TRUE(s.aligned);
    EXPECT_NEAR(s.rotation_deg, -deg, 1e-9);
    EXPECT_EQ(s.anchor_footfall, 4);  // t = 5 s, the first 5 m from the start
    EXPECT_NEAR(s.max_m, 0.0, 1e-9);
    EXPECT_NEAR(s.heading_max_deg, 0.0, 1e-9);
  }
  // Farther than the walk ever gets: the farthest footfall anchors.
  options.align_min_distance_m = 100.0;
  const auto far = score_truth(track(10.0), dir, options);
  EXPECT_EQ(far.anchor_footfall, 15);
  EXPECT_NEAR(far.max_m, 0.0, 1e-9);
}

TEST_F(EvalTruth, AlignmentNeverMirrors) {
  // The truth mirrored about the first leg (y -> -y): a rotation cannot fix the second leg.
  auto rows = track(0.0);
  for (auto& r : rows) r.y = -r.y;
  TruthOptions options;
  options.align_min_distance_m = 5.0;
  const auto s = score_truth(rows, write_sim(), options);
  EXPECT_NEAR(s.rotation_deg, 0.0, 1e-9);
  EXPECT_NEAR(s.final_m, 12.0, 1e-9);
}

TEST_F(EvalTruth, HeadingOffsetIsReported) {
  // +7 deg outdoors, -7 deg indoors (353 against 0: wrapped), and the track 0.2 m high.
  const auto s = score_truth(track(0.0, 7.0, 0.2), write_sim());
  EXPECT_NEAR(s.mean_m, 0.0, kTol);
  EXPECT_NEAR(s.heading_mean_deg, (10.0 * 7.0 - 6.0 * 7.0) / 16.0, 1e-9);
  EXPECT_NEAR(s.heading_mean_abs_deg, 7.0, 1e-9);
  EXPECT_NEAR(s.heading_rms_deg, 7.0, 1e-9);
  EXPECT_NEAR(s.heading_max_deg, 7.0, 1e-9);
  EXPECT_NEAR(s.per_footfall.back().heading_error_deg, -7.0, 1e-9);
  EXPECT_NEAR(s.vertical_mean_m, 0.2, 1e-12);
  EXPECT_NEAR(s.vertical_final_m, 0.2, 1e-12);
}

TEST_F(EvalTruth, BreakdownPerContext) {
  const auto s = score_truth(track(10.0), write_sim());
  ASSERT_EQ(s.contexts.size(), 2u);
  EXPECT_EQ(s.contexts[0].name, "outdoor");  // order of first appearance
  const double chord = 2.0 * std::sin(5.0 * kDeg);
  const auto& out = context(s, "outdoor");
  EXPECT_EQ(out.footfalls, 10u);
  EXPECT_NEAR(out.distance_m, 10.0, 1e-9);
  EXPECT_NEAR(out.mean_m, chord * 5.5, 1e-9);
  EXPECT_NEAR(out.max_m, chord * 10.0, 1e-9);
  EXPECT_NEAR(out.heading_mean_abs_deg, 10.0, 1e-9);
  // The error vector is linear in the position: each metre walked adds `chord` metres.
  EXPECT_NEAR(out.drift_m, chord * 10.0, 1e-9);
  EXPECT_NEAR(out.drift_pct, 100.0 * chord, 1e-9);
  const auto& in = context(s, "indoor");
  EXPECT_EQ(in.footfalls, 6u);
  EXPECT_NEAR(in.distance_m, 6.0, 1e-9);
  EXPECT_NEAR(in.max_m, chord * std::hypot(10.0, 6.0), 1e-9);
  EXPECT_NEAR(in.drift_pct, 100.0 * chord, 1e-9);
  EXPECT_NEAR(in.heading_max_deg, 10.0, 1e-9);
}

TEST(EvalTruthMatching, OneToOneWithinTolerance) {
  // Truth stances end at 1..5 s; the track has one early, one exact, a double detection, one
  // too late and one exact footfall.
  std::vector<TrackRow> track;
  std::vector<TruthPose> poses;
  for (const double t : {0.9, 2.0, 2.1, 3.3, 5.0}) {
    track.push_back({t, 0.0, 0.0, 0.0, 0.0});
    TruthPose p;
    p.t = t;
    p.context = "outdoor";
    poses.push_back(p);
  }
  std::vector<SimFootfall> stances;
  for (int i = 0; i < 5; ++i) stances.push_back({10 + i, 1.0 + i, 0, 0, 0, 0, "outdoor"});
  const auto s = score_truth(track, poses, stances);
  EXPECT_EQ(s.matched, 3u);
  EXPECT_EQ(s.missed, 2u);  // 3 s (3.3 is too late) and 4 s
  EXPECT_EQ(s.extra, 2u);   // 2.1 (its stance went to 2.0) and 3.3
  EXPECT_NEAR(s.match_mean_abs_dt_s, 0.1 / 3.0, 1e-9);
  EXPECT_EQ(s.per_footfall[0].truth_footfall, 10);
  EXPECT_EQ(s.per_footfall[1].truth_footfall, 11);
  EXPECT_EQ(s.per_footfall[2].truth_footfall, -1);
  EXPECT_EQ(s.per_footfall[3].truth_footfall, -1);
  EXPECT_EQ(s.per_footfall[4].truth_footfall, 14);
  EXPECT_TRUE(std::isnan(s.mean_pct));  // the truth never moved: no percentage

  TruthOptions wide;
  wide.match_tolerance_s = 0.35;
  EXPECT_EQ(score_truth(track, poses, stances, wide).matched, 4u);
  EXPECT_EQ(score_truth(track, poses, {}).missed, 0u);
  EXPECT_EQ(score_truth(track, poses, {}).extra, 5u);
}

TEST(EvalTruthMatching, BadArguments) {
  EXPECT_THROW(score_truth({}, std::vector<TruthPose>{}, {}), std::invalid_argument);
  std::vector<TrackRow> track{{1.0, 0, 0, 0, 0}};
  TruthPose p;
  p.t = 2.0;
  EXPECT_THROW(score_truth(track, {p}, {}), std::invalid_argument);  // times differ
  EXPECT_THROW(score_truth(track, std::vector<TruthPose>{}, {}), std::invalid_argument);
  p.t = 1.0;
  TruthOptions align;
  align.align_min_distance_m = 5.0;
  EXPECT_THROW(score_truth(track, {p}, {}, align), std::invalid_argument);  // never moved
}

TEST_F(EvalTruth, MissingFolderOrFile) {
  const auto nowhere = (dir_ / "nowhere").string();
  expect_input_error([&] { score_truth(track(0.0), nowhere); }, nowhere, 0, "not a directory");
  write("truth.csv", truth_csv());
  const auto footfalls = (dir_ / "footfalls.csv").string();
  expect_input_error([&] { score_truth(track(0.0), dir_.string()); }, footfalls, 0,
                     "cannot open file");
}

TEST_F(EvalTruth, TableAndJson) {
  TruthOptions options;
  options.align_min_distance_m = 5.0;
  const auto s = score_truth(track(10.0, 3.0), write_sim(), options);
  const auto table = format_table(s, 7u);
  EXPECT_NE(table.find("16 footfalls in the track, 16 truth stances (seed 7)"), std::string::npos)
      << table;
  EXPECT_NE(table.find("16 matched"), std::string::npos) << table;
  EXPECT_NE(table.find("rotation -10.00 deg"), std::string::npos) << table;
  EXPECT_NE(table.find("\noutdoor "), std::string::npos) << table;
  EXPECT_NE(table.find("\nindoor "), std::string::npos) << table;

  const auto json = to_json(s, 7u);
  EXPECT_EQ(json.rfind("{\"format_version\":1,\"pdrnav_version\":", 0), 0u) << json;
  EXPECT_NE(json.find("\"command\":\"evaluate\",\"mode\":\"truth\",\"footfalls\":16,"), std::string::npos) << json;
  for (const char* key :
       {"\"matched\":16", "\"missed\":0", "\"distance_m\":16", "\"aligned\":true",
        "\"rotation_deg\":-10", "\"anchor_footfall\":4", "\"contexts\":{\"outdoor\":{\"footfalls\":10,",
        "\"indoor\":{\"footfalls\":6,", "\"heading_mean_abs_deg\":3", "\"seed\":7}"}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
  }
  const auto plain = to_json(score_truth(track(0.0), dir_.string()));
  EXPECT_NE(plain.find("\"aligned\":false,\"rotation_deg\":0,\"anchor_footfall\":null"),
            std::string::npos)
      << plain;
  EXPECT_EQ(plain.find("seed"), std::string::npos);
}
