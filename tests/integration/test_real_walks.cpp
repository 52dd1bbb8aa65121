// Accuracy of the PDR core on real walks, one configuration for all (config/pdr-only.yaml).
// The bounds are the figures the shipped defaults reach, with a small margin: a change that
// makes any walk worse fails here. docs/accuracy.md has the table and the targets.
#include <gtest/gtest.h>

#include <cstdio>

#include "pdrnav/eval/ground_truth.hpp"
#include "pdrnav/eval/scoring.hpp"
#include "walk_fixture.hpp"

namespace pdrnav::testing {
namespace {

struct LordWalk {
  int number;
  const char* sensor;
  double max_mean_pct;  // bound on the mean stride error, % of distance
  double max_max_pct;   // bound on the largest stride error, % of distance
  std::size_t max_missed;
};

class LordWalkAccuracy : public ::testing::TestWithParam<LordWalk> {};

TEST_P(LordWalkAccuracy, StridePositionsAgainstGroundControlPoints) {
  const LordWalk w = GetParam();
  const std::string base = "lord-3dm-gx5-25/SensorConnectData_" + std::to_string(w.number);
  const WalkRun run = run_walk(base + ".csv.gz", w.sensor);
  const auto truth = eval::read_gcp_ground_truth(data_path(base + "_GCP.csv"),
                                                 data_path(base + "_strideIndex_timestamp_gcpX_gcpY.csv"));
  const eval::GcpScore score = eval::score_gcp(run.track, truth);
  const eval::StrideMetrics& st = score.stride_stats;
  std::printf("walk %d: %zu footfalls for %zu strides, %zu missed, mean %.2f %% max %.2f %% final %.2f %% of %.1f m; "
              "stride ratio %.4f, similarity scale %.4f; stride heading RMS %.2f deg; rolling height %.3f m\n",
              w.number, score.footfalls, score.strides, score.missed, score.mean_pct, score.max_pct, score.final_pct,
              score.distance_m, st.stride_ratio_median, st.similarity_scale, st.heading_rms_deg,
              run.summary.pdr.rolling_height_m);
  // Issue 9's acceptance: strides neither short nor long, on every walk, one configuration.
  EXPECT_NEAR(st.stride_ratio_median, 1.0, 0.01);
  EXPECT_LE(score.mean_pct, w.max_mean_pct);
  EXPECT_LE(score.max_pct, w.max_max_pct);
  EXPECT_LE(score.missed, w.max_missed);
  // Distance travelled agrees with the floor grid.
  EXPECT_NEAR(run.summary.distance_m / score.distance_m, 1.0, 0.03);
  // The mount's height above the rolling contact is a physical length: the same unit on the
  // same shoe gives the same few centimetres on every walk.
  EXPECT_GT(run.summary.pdr.rolling_height_m, 0.04);
  EXPECT_LT(run.summary.pdr.rolling_height_m, 0.13);
}

// Bounds: the figures the defaults reach (docs/accuracy.md), with a small margin, so a change
// that makes any walk worse fails here. Where they exceed issue 9's targets (mean <= 0.6 %,
// max <= 1.5 %) the accuracy document says so and why.
INSTANTIATE_TEST_SUITE_P(Lord, LordWalkAccuracy,
                         ::testing::Values(LordWalk{31, "lord-3dm-gx5-25", 0.6, 2.95, 0},
                                           LordWalk{32, "lord-3dm-gx5-25", 0.8, 2.15, 0},
                                           LordWalk{33, "lord-3dm-gx5-25", 0.4, 0.8, 0},
                                           LordWalk{34, "lord-3dm-gx5-25", 0.45, 1.2, 0},
                                           LordWalk{35, "lord-3dm-gx5-25", 0.6, 1.2, 0},
                                           LordWalk{39, "lord-3dm-gx5-25", 0.45, 1.35, 2},
                                           LordWalk{42, "lord-3dm-gx5-25-compensated", 0.6, 1.65, 2},
                                           LordWalk{43, "lord-3dm-gx5-25-compensated", 0.65, 1.35, 0}),
                         [](const auto& info) { return "walk" + std::to_string(info.param.number); });

struct LoopWalk {
  const char* file;
  double max_end_pct;
};

class XioLoopClosure : public ::testing::TestWithParam<LoopWalk> {};

TEST_P(XioLoopClosure, FootReturnsToTheStart) {
  const LoopWalk w = GetParam();
  const WalkRun run = run_walk(w.file, "xio-ngimu");
  const eval::LoopScore loop = eval::score_loop(run.track);
  std::printf("%s: %zu footfalls, %.2f m, end %.3f m from start = %.2f %%\n", w.file, loop.footfalls, loop.distance_m,
              loop.end_to_start_m, loop.end_to_start_pct);
  EXPECT_LE(loop.end_to_start_pct, w.max_end_pct);
  // The x-io logs repeat rows and skip samples: the guard must have seen and counted them.
  EXPECT_GT(run.summary.pdr.timing.duplicate_rows, 100u);
  EXPECT_GT(loop.distance_m, 15.0);
}

INSTANTIATE_TEST_SUITE_P(Xio, XioLoopClosure,
                         // Issue 9: each loop <= 0.4 % (short 0.21 %, long 0.17 %).
                         ::testing::Values(LoopWalk{"xio-ngimu/short_walk.csv.gz", 0.4},
                                           LoopWalk{"xio-ngimu/long_walk.csv.gz", 0.4}),
                         [](const auto& info) { return std::string(info.index == 0 ? "short" : "long"); });

TEST(OpenShoe820Hz, FigureEightReturnsNearItsStart) {
  const WalkRun run = run_walk("openshoe-820hz/OpenShoeDataSet.txt.gz", "openshoe");
  const eval::LoopScore loop = eval::score_loop(run.track);
  std::printf("openshoe: %zu footfalls, %.2f m, end %.3f m from start = %.2f %%\n", loop.footfalls, loop.distance_m,
              loop.end_to_start_m, loop.end_to_start_pct);
  // Upstream's figure-eight is about 8 m x 29 m; no truth is published beyond "ends near the start".
  EXPECT_GT(loop.distance_m, 20.0);
  EXPECT_LT(loop.end_to_start_m, 0.486);  // 0.486 m before the rolling-contact stance (issue 9: not worse); now 0.444
}

}  // namespace
}  // namespace pdrnav::testing
