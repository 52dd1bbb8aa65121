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
  double max_mean_pct;  // bound on the mean stride error, % of distance
  double max_max_pct;   // bound on the largest stride error, % of distance
};

class LordWalkAccuracy : public ::testing::TestWithParam<LordWalk> {};

TEST_P(LordWalkAccuracy, StridePositionsAgainstGroundControlPoints) {
  const LordWalk w = GetParam();
  const std::string base = "lord-3dm-gx5-25/SensorConnectData_" + std::to_string(w.number);
  const WalkRun run = run_walk(base + ".csv.gz", "lord-3dm-gx5-25");
  const auto truth = eval::read_gcp_ground_truth(data_path(base + "_GCP.csv"),
                                                 data_path(base + "_strideIndex_timestamp_gcpX_gcpY.csv"));
  const eval::GcpScore score = eval::score_gcp(run.track, truth);
  std::printf("walk %d: %zu footfalls for %zu strides, %zu missed, mean %.2f %% max %.2f %% final %.2f %% of %.1f m\n",
              w.number, score.footfalls, score.strides, score.missed, score.mean_pct, score.max_pct, score.final_pct,
              score.distance_m);
  EXPECT_LE(score.mean_pct, w.max_mean_pct);
  EXPECT_LE(score.max_pct, w.max_max_pct);
  // Every stride of the walk is a footfall of the track, give or take one at the ends.
  EXPECT_LE(score.missed, 1u);
  // Distance travelled agrees with the floor grid to a few percent.
  EXPECT_NEAR(run.summary.distance_m / score.distance_m, 1.0, 0.06);
}

INSTANTIATE_TEST_SUITE_P(Lord, LordWalkAccuracy,
                         // 32 was 0.5/0.9 with a ZARU in every stance; that ZARU put 33 at 1.13/2.97
                         // (bias learnt from turning stances), so 32 now sits inside the 1 %/2 % goal.
                         ::testing::Values(LordWalk{31, 0.6, 2.0}, LordWalk{32, 0.8, 1.95}, LordWalk{33, 0.9, 1.8},
                                           LordWalk{34, 1.0, 1.8}, LordWalk{35, 0.7, 1.25}),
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
                         ::testing::Values(LoopWalk{"xio-ngimu/short_walk.csv.gz", 0.35},
                                           LoopWalk{"xio-ngimu/long_walk.csv.gz", 0.7}),
                         [](const auto& info) { return std::string(info.index == 0 ? "short" : "long"); });

TEST(OpenShoe820Hz, FigureEightReturnsNearItsStart) {
  const WalkRun run = run_walk("openshoe-820hz/OpenShoeDataSet.txt.gz", "openshoe");
  const eval::LoopScore loop = eval::score_loop(run.track);
  std::printf("openshoe: %zu footfalls, %.2f m, end %.3f m from start = %.2f %%\n", loop.footfalls, loop.distance_m,
              loop.end_to_start_m, loop.end_to_start_pct);
  // Upstream's figure-eight is about 8 m x 29 m; no truth is published beyond "ends near the start".
  EXPECT_GT(loop.distance_m, 20.0);
  EXPECT_LT(loop.end_to_start_m, 0.6);
}

}  // namespace
}  // namespace pdrnav::testing
