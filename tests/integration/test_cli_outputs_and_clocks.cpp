// Issue 10, findings 1, 3 and 6 (CLI part): an output never destroys an input; a clock that
// jumps back starts a new segment and the track goes on; a rate too low for ZUPT navigation
// or timestamps a double cannot resolve are errors that say so; non-finite numbers on the
// command line are refused; a failed write of stdout is a failed command.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "pdrnav/eval/track_file.hpp"
#include "scratch_dir_test.hpp"

namespace pdrnav::testing {
namespace {

namespace fs = std::filesystem;

const std::string kConfig = PDRNAV_CONFIG_DIR;
const std::string kData = PDRNAV_TEST_DATA_DIR;
const std::string kWalk = kData + "/lord-3dm-gx5-25/SensorConnectData_32.csv.gz";

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

class CliOutputs : public ScratchDirTest {
 protected:
  std::string run_args(const std::string& input, const std::string& output, const std::string& sensor = "lord-3dm-gx5-25") {
    return "run --config '" + kConfig + "/pdr-only.yaml' " + (sensor.empty() ? "" : "--sensor " + sensor + " ") +
           "--input '" + input + "' --output '" + output + "' --no-progress --json";
  }
  // The walk as canonical CSV, for timestamp surgery.
  std::string canonical() {
    const std::string out = (dir_ / "walk32.csv").string();
    const CliRun r = run_cli("convert --input '" + kWalk + "' --sensor lord-3dm-gx5-25 --output '" + out + "'");
    EXPECT_EQ(r.status, 0) << r.output;
    return out;
  }
  // Rewrites the time column of a canonical CSV: row k (0-based, after the header) gets f(k, t).
  template <class F>
  std::string retimed(const std::string& in, const std::string& name, F f) {
    const auto all = lines(in);
    const std::string path = (dir_ / name).string();
    std::ofstream out(path);
    out << all.front() << "\n";
    for (std::size_t i = 1; i < all.size(); ++i) {
      const std::size_t comma = all[i].find(',');
      char t[64];
      if (!f(i - 1, std::stod(all[i].substr(0, comma)), t, sizeof t)) continue;
      out << t << all[i].substr(comma) << "\n";
    }
    return path;
  }
};

TEST_F(CliOutputs, RunRefusesAnOutputThatIsItsInput) {
  const std::string in = (dir_ / "w.csv.gz").string();
  fs::copy_file(kWalk, in);
  const std::string before = slurp(in);
  const std::string alias = (dir_ / "." / "w.csv.gz").string();
  const CliRun r = run_cli(run_args(in, alias));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("--output is the same file as --input"), std::string::npos) << r.output;
  EXPECT_EQ(slurp(in), before);  // the recording is untouched

  fs::create_symlink(in, dir_ / "link.csv.gz");
  EXPECT_EQ(run_cli(run_args(in, (dir_ / "link.csv.gz").string())).status, 1);
  EXPECT_EQ(slurp(in), before);
}

TEST_F(CliOutputs, RunRefusesToOverwriteItsConfigOrMixTwoOutputs) {
  const std::string config = (dir_ / "c.yaml").string();
  fs::copy_file(kConfig + "/pdr-only.yaml", config);
  const std::string before = slurp(config);
  CliRun r = run_cli("run --config '" + config + "' --sensor lord-3dm-gx5-25 --input '" + kWalk + "' --output '" + config +
                     "' --no-progress");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("--output is the same file as --config"), std::string::npos) << r.output;
  EXPECT_EQ(slurp(config), before);

  const std::string track = (dir_ / "t.csv").string();
  r = run_cli(run_args(kWalk, track) + " --aid-log '" + track + "'");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("--aid-log is the same file as --output"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(track));  // refused before anything was opened
}

TEST_F(CliOutputs, ConvertCalibrateAndEvaluateRefuseOverwritingTheirInputs) {
  const std::string in = (dir_ / "w.csv.gz").string();
  fs::copy_file(kWalk, in);
  const std::string before = slurp(in);
  CliRun r = run_cli("convert --input '" + in + "' --sensor lord-3dm-gx5-25 --output '" + in + "'");
  EXPECT_EQ(r.status, 1) << r.output;
  r = run_cli("calibrate --input '" + in + "' --sensor lord-3dm-gx5-25 --output '" + in + "' --no-progress");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("--output is the same file as --input"), std::string::npos) << r.output;
  EXPECT_EQ(slurp(in), before);

  const std::string track = (dir_ / "t.csv").string();
  ASSERT_EQ(run_cli(run_args(kWalk, track)).status, 0);
  const std::string track_before = slurp(track);
  r = run_cli("evaluate '" + track + "' --gcp '" + kData + "/lord-3dm-gx5-25/SensorConnectData_32_GCP.csv' --per-stride '" +
              track + "'");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("--per-stride is the same file as track"), std::string::npos) << r.output;
  EXPECT_EQ(slurp(track), track_before);
}

TEST_F(CliOutputs, HelpSaysOutputsAreOverwritten) {
  const CliRun r = run_cli("run --help");
  EXPECT_NE(r.output.find("overwritten if it exists"), std::string::npos) << r.output;
}

TEST_F(CliOutputs, AFailedWriteOfStdoutIsAFailedCommand) {
  // The summary cannot be written: that must not look like success.
  const std::string cmd = std::string("'") + PDRNAV_CLI + "' " + run_args(kWalk, (dir_ / "t.csv").string()) +
                          " > /dev/full 2> '" + (dir_ / "err.txt").string() + "'";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(slurp((dir_ / "err.txt").string()).find("writing standard output failed"), std::string::npos);
  // The track itself is complete: only the summary was lost.
  EXPECT_GT(eval::read_track_csv((dir_ / "t.csv").string()).size(), 60u);
}

TEST_F(CliOutputs, NonFiniteNumbersOnTheCommandLineAreRefused) {
  const std::string track = (dir_ / "t.csv").string();
  CliRun r = run_cli(run_args(kWalk, track) + " --context nan:indoor");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("'nan:indoor': bad time"), std::string::npos) << r.output;
  EXPECT_NE(run_cli(run_args(kWalk, track) + " --context inf:indoor").status, 0);
  ASSERT_EQ(run_cli(run_args(kWalk, track)).status, 0);
  r = run_cli("evaluate '" + track + "' --truth '" + dir_.string() + "' --align nan");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("must be a finite number"), std::string::npos) << r.output;
  EXPECT_NE(run_cli("igrf --lat nan --lon 0 --year 2025").status, 0);
  EXPECT_NE(run_cli("calibrate --input '" + kWalk + "' --output x.yaml --from nan").status, 0);
}

// Half the walk behind a clock stepped back 200 s: before, everything after the step was
// dropped as "time reversals" (31,325 of 62,650 samples) with exit 0.
TEST_F(CliOutputs, AClockThatJumpsBackStartsANewSegmentAndTheTrackGoesOn) {
  const std::string walk = canonical();
  const std::string base_track = (dir_ / "base.csv").string();
  const CliRun base = run_cli(run_args(walk, base_track, ""));
  ASSERT_EQ(base.status, 0) << base.output;
  const std::size_t rows = lines(walk).size() - 1;
  const std::string jumped = retimed(walk, "jumped.csv", [&](std::size_t k, double t, char* out, std::size_t n) {
    std::snprintf(out, n, "%.6f", k >= rows / 2 ? t - 200.0 : t);
    return true;
  });
  const CliRun r = run_cli(run_args(jumped, (dir_ / "jumped_track.csv").string(), ""));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("clock jumped back 200.0"), std::string::npos) << r.output;
  EXPECT_NEAR(json_number(r.output, "footfalls"), json_number(base.output, "footfalls"), 1.0) << r.output;
  EXPECT_NEAR(json_number(r.output, "distance_m"), json_number(base.output, "distance_m"),
              0.002 * json_number(base.output, "distance_m"));
  EXPECT_EQ(json_number(r.output, "time_reversals"), 0.0);
  EXPECT_NEAR(json_number(r.output, "duration_s"), json_number(base.output, "duration_s"), 0.1);
  // Track time stays monotonic across the jump.
  const auto track = eval::read_track_csv((dir_ / "jumped_track.csv").string());
  for (std::size_t i = 1; i < track.size(); ++i) ASSERT_GT(track[i].t, track[i - 1].t) << i;

  // One stray row 200 s back in the middle is not a new segment: the old clock resumes.
  const std::string stray = retimed(walk, "stray.csv", [&](std::size_t k, double t, char* out, std::size_t n) {
    std::snprintf(out, n, "%.6f", k == rows / 2 ? t - 200.0 : t);
    return true;
  });
  const CliRun s = run_cli(run_args(stray, (dir_ / "stray_track.csv").string(), ""));
  ASSERT_EQ(s.status, 0) << s.output;
  EXPECT_EQ(s.output.find("clock jumped back"), std::string::npos) << s.output;
  EXPECT_NEAR(json_number(s.output, "duration_s"), json_number(base.output, "duration_s"), 0.1);
  EXPECT_NEAR(json_number(s.output, "distance_m"), json_number(base.output, "distance_m"),
              0.002 * json_number(base.output, "distance_m"));
}

// 10 Hz gave a 78 m track for a 366 m walk with exit 0.
TEST_F(CliOutputs, ARateTooLowForZuptNavigationIsAnError) {
  const std::string walk = canonical();
  const std::string slow = retimed(walk, "slow.csv", [](std::size_t k, double t, char* out, std::size_t n) {
    std::snprintf(out, n, "%.6f", t);
    return k % 20 == 0;  // 200 Hz -> 10 Hz
  });
  const CliRun r = run_cli(run_args(slow, (dir_ / "t.csv").string(), ""));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("slow.csv:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sample rate 10.0 Hz is too low for zero-velocity navigation"), std::string::npos) << r.output;
}

// Timestamps near 1e15 s gave 1,048 m for a 369 m walk: a double holds them to 0.125 s.
TEST_F(CliOutputs, TimestampsADoubleCannotResolveAreAnError) {
  const std::string walk = canonical();
  const std::string big = retimed(walk, "big.csv", [](std::size_t, double t, char* out, std::size_t n) {
    std::snprintf(out, n, "%.6f", t + 1e15);
    return true;
  });
  const CliRun r = run_cli(run_args(big, (dir_ / "t.csv").string(), ""));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("big.csv:2: timestamp 1e+15 s is too large"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace pdrnav::testing
