// The LORD 3DM-GX5-25 ground truth as shipped, and `pdrnav evaluate` end to end on tracks
// synthesized from it (real tracks come from `pdrnav run`, tested elsewhere).
#include <gtest/gtest.h>

#include "scratch_dir_test.hpp"

#include "cli_runner.hpp"
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "pdrnav/eval/ground_truth.hpp"

using namespace pdrnav::eval;

namespace {

namespace fs = std::filesystem;

const fs::path kLord = fs::path(PDRNAV_TEST_DATA_DIR) / "lord-3dm-gx5-25";

std::string gcp_file(int walk) {
  return (kLord / ("SensorConnectData_" + std::to_string(walk) + "_GCP.csv")).string();
}
std::string strides_file(int walk) {
  return (kLord / ("SensorConnectData_" + std::to_string(walk) +
                   "_strideIndex_timestamp_gcpX_gcpY.csv"))
      .string();
}

struct Walk {
  int number;
  std::size_t strides;  // GCP rows, the start included
  double length_m;      // GCP polyline
};
// Published as about 47.9, 79.6, 64.2, 39.8 and 55.5 m.
constexpr std::array<Walk, 5> kWalks = {{{31, 34, 47.855},
                                         {32, 62, 79.587},
                                         {33, 48, 64.162},
                                         {34, 25, 39.845},
                                         {35, 29, 55.490}}};

using Run = pdrnav::testing::CliRun;
using pdrnav::testing::json_number;
using pdrnav::testing::run_cli;

class EvaluateCli : public pdrnav::testing::ScratchDirTest {
 protected:

  // The walk's GCPs rotated (and mirrored) into a navigation frame, one row per stride, with
  // the extra columns a real track has.
  std::string synthetic_track(int walk, double deg, bool mirror, double scale = 1.0) {
    const auto truth = read_gcp_ground_truth(gcp_file(walk), strides_file(walk));
    const double a = deg * std::numbers::pi / 180.0;
    const auto path = (dir_ / "track.csv").string();
    std::ofstream out(path);
    out.precision(17);
    out << "t,x,y,z,heading_deg,step_length_m\n";
    for (const auto& s : truth) {
      const double y = mirror ? -s.y : s.y;
      out << s.t << ',' << scale * (std::cos(a) * s.x - std::sin(a) * y) << ','
          << scale * (std::sin(a) * s.x + std::cos(a) * y) << ",0,0,0.7\n";
    }
    return path;
  }

};

}  // namespace

TEST(LordGroundTruth, FilesAgreeForEveryWalk) {
  for (const auto& walk : kWalks) {
    SCOPED_TRACE("walk " + std::to_string(walk.number));
    const auto gcp = read_gcp_csv(gcp_file(walk.number));
    const auto times = read_stride_times_csv(strides_file(walk.number));
    ASSERT_EQ(gcp.size(), walk.strides);
    ASSERT_EQ(times.size(), gcp.size());
    for (std::size_t i = 0; i < gcp.size(); ++i) {
      EXPECT_EQ(gcp[i].stride, static_cast<long long>(i));
      if (i > 0) {
        EXPECT_GT(times[i].t, times[i - 1].t);
        EXPECT_GT(times[i].sample_index, times[i - 1].sample_index);
      }
    }
    EXPECT_EQ(gcp.front().x, 0.0);  // stride 0 is the start
    EXPECT_EQ(gcp.front().y, 0.0);
    // The log is 200 Hz and starts at t = 0: index and time tell the same story.
    EXPECT_NEAR(times.back().t, times.back().sample_index / 200.0, 0.05);

    const auto truth = read_gcp_ground_truth(gcp_file(walk.number), strides_file(walk.number));
    EXPECT_NEAR(gcp_path_length(truth), walk.length_m, 5e-4);
    EXPECT_EQ(resolve_stride_times_path(gcp_file(walk.number)), strides_file(walk.number));
  }
}

TEST_F(EvaluateCli, RotatedGroundTruthScoresZero) {
  const auto track = synthetic_track(31, 37.0, false);
  const auto r = run_cli("evaluate '" + track + "' --gcp '" + gcp_file(31) + "' --json");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.rfind("{\"format_version\":1,\"pdrnav_version\":", 0), 0u) << r.output;
  EXPECT_NE(r.output.find("\"command\":\"evaluate\",\"mode\":\"gcp\""), std::string::npos) << r.output;
  EXPECT_EQ(json_number(r.output, "strides"), 34);
  EXPECT_EQ(json_number(r.output, "missed"), 0);
  EXPECT_NEAR(json_number(r.output, "distance_m"), 47.855, 5e-4);
  EXPECT_NEAR(json_number(r.output, "mean_m"), 0.0, 1e-9);
  EXPECT_NEAR(json_number(r.output, "max_m"), 0.0, 1e-9);
  EXPECT_NEAR(json_number(r.output, "rotation_deg"), 37.0, 1e-9);
  EXPECT_NE(r.output.find("\"mirrored\":false"), std::string::npos);
}

TEST_F(EvaluateCli, MirroredGroundTruthIsDetected) {
  const auto track = synthetic_track(33, -100.0, true);
  const auto r = run_cli("evaluate '" + track + "' --gcp '" + gcp_file(33) + "' --stride-times '" +
                         strides_file(33) + "' --json");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("\"mirrored\":true"), std::string::npos) << r.output;
  EXPECT_NEAR(json_number(r.output, "max_m"), 0.0, 1e-9);
}

// Issue 9: strides 2.5 % short show as their ratio and scale, in the JSON, the table and
// the per-stride file (one row per stride; the heading is right, so its error is 0).
TEST_F(EvaluateCli, ShortStridesShowInTheRatioAndThePerStrideFile) {
  const auto track = synthetic_track(32, 25.0, false, 0.975);
  const auto rows = (dir_ / "strides.csv").string();
  const auto r = run_cli("evaluate '" + track + "' --gcp '" + gcp_file(32) + "' --per-stride '" + rows + "' --json");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NEAR(json_number(r.output, "stride_ratio"), 0.975, 1e-9);
  EXPECT_NEAR(json_number(r.output, "similarity_scale"), 0.975, 1e-9);
  EXPECT_NEAR(json_number(r.output, "stride_heading_rms_deg"), 0.0, 1e-6);
  std::ifstream in(rows);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,distance_m,error_m,stride_m,truth_stride_m,heading_error_deg");
  int n = 0;
  while (std::getline(in, line)) ++n;
  EXPECT_EQ(n, 61);  // 62 GCP rows, the start included
  const auto table = run_cli("evaluate '" + track + "' --gcp '" + gcp_file(32) + "'");
  ASSERT_EQ(table.status, 0) << table.output;
  EXPECT_NE(table.output.find("0.9750"), std::string::npos) << table.output;
  // An unwritable per-stride file is an error naming it, after the scoring.
  const auto bad = run_cli("evaluate '" + track + "' --gcp '" + gcp_file(32) + "' --per-stride /nonexistent-dir/s.csv");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("/nonexistent-dir/s.csv"), std::string::npos) << bad.output;
}

TEST_F(EvaluateCli, TableAndLoop) {
  const auto track = synthetic_track(34, 10.0, false);
  const auto table = run_cli("evaluate '" + track + "' --gcp '" + gcp_file(34) + "'");
  ASSERT_EQ(table.status, 0) << table.output;
  EXPECT_NE(table.output.find("% of distance"), std::string::npos) << table.output;
  EXPECT_NE(table.output.find("39.845"), std::string::npos) << table.output;

  const auto loop = run_cli("evaluate '" + track + "' --loop --json");
  ASSERT_EQ(loop.status, 0) << loop.output;
  EXPECT_EQ(loop.output.rfind("{\"format_version\":1,\"pdrnav_version\":", 0), 0u) << loop.output;
  EXPECT_NE(loop.output.find("\"command\":\"evaluate\",\"mode\":\"loop\""), std::string::npos) << loop.output;
  // Walk 34 ends at (0.150, 0.623) on the grid, and a rotation keeps that distance.
  EXPECT_NEAR(json_number(loop.output, "end_to_start_m"), std::hypot(0.150, 0.623), 1e-9);
}

TEST_F(EvaluateCli, UsageAndInputErrors) {
  EXPECT_EQ(run_cli("evaluate --help").status, 0);
  const auto track = synthetic_track(35, 0.0, false);
  EXPECT_NE(run_cli("evaluate '" + track + "'").status, 0);  // no mode
  EXPECT_NE(run_cli("evaluate '" + track + "' --loop --gcp '" + gcp_file(35) + "'").status, 0);
  EXPECT_NE(run_cli("evaluate '" + track + "' --loop --stride-times x.csv").status, 0);

  const auto bad = (dir_ / "bad.csv").string();
  std::ofstream(bad) << "t,x,y,z,heading_deg\n1,0,0,0,0\n2,0,oops,0,0\n";
  const auto r = run_cli("evaluate '" + bad + "' --loop");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("pdrnav: error: " + bad + ":3: column 'y'"), std::string::npos)
      << r.output;

  // A GCP file whose stride times cannot be found.
  const auto lonely = (dir_ / "lonely_GCP.csv").string();
  fs::copy_file(gcp_file(35), lonely);
  const auto nostrides = run_cli("evaluate '" + track + "' --gcp '" + lonely + "'");
  EXPECT_EQ(nostrides.status, 1);
  EXPECT_NE(nostrides.output.find("--stride-times"), std::string::npos) << nostrides.output;
}
