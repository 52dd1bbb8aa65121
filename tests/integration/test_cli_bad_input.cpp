// `pdrnav run` on broken inputs: one line on stderr naming file:line (or the config key
// path), a non-zero exit, no crash, and the track rows written before the error kept.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "pdrnav/eval/track_file.hpp"
#include "scratch_dir_test.hpp"

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;
  bool signalled = false;
  std::string stderr_text;
};

class CliBadInput : public pdrnav::testing::ScratchDirTest {
 protected:

  Result run(const std::string& args) {
    const std::string err = (dir_ / "stderr.txt").string();
    const std::string cmd = std::string(PDRNAV_CLI) + " " + args + " > /dev/null 2> " + err;
    const int status = std::system(cmd.c_str());
    Result r;
    r.signalled = WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) >= 128);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream in(err);
    std::stringstream ss;
    ss << in.rdbuf();
    r.stderr_text = ss.str();
    return r;
  }

  Result run_canonical(const std::string& log) {
    return run("run --config " + std::string(PDRNAV_CONFIG_DIR) + "/pdr-only.yaml --input " + log + " --output " +
               (dir_ / "track.csv").string());
  }

  static void expect_one_line_error(const Result& r, const std::string& where) {
    EXPECT_FALSE(r.signalled) << r.stderr_text;
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.stderr_text.find(where), std::string::npos) << "stderr: " << r.stderr_text;
    ASSERT_FALSE(r.stderr_text.empty());
    EXPECT_EQ(r.stderr_text.find('\n'), r.stderr_text.size() - 1) << "more than one line: " << r.stderr_text;
  }

  // A still second then walking-like motion, canonical columns, 100 Hz.
  static std::string good_rows(int n, double t0 = 0.0) {
    std::string s;
    char line[160];
    for (int k = 0; k < n; ++k) {
      std::snprintf(line, sizeof line, "%.3f,0.001,-0.002,0.0005,0.01,0.02,9.81\n", t0 + 0.01 * k);
      s += line;
    }
    return s;
  }

};

constexpr const char* kHeader = "t,gx,gy,gz,ax,ay,az\n";

TEST_F(CliBadInput, EmptyFile) {
  const std::string f = write("empty.csv", "");
  expect_one_line_error(run_canonical(f), f + ":1:");
}

TEST_F(CliBadInput, MissingColumns) {
  const std::string f = write("missing.csv", "t,gx,gy,gz,ax,ay\n0,0,0,0,0,0\n");
  const Result r = run_canonical(f);
  expect_one_line_error(r, f + ":1:");
  EXPECT_NE(r.stderr_text.find("az"), std::string::npos) << r.stderr_text;
}

TEST_F(CliBadInput, NonNumericCell) {
  const std::string f = write("text.csv", std::string(kHeader) + good_rows(5) + "0.05,0.1,abc,0,0,0,9.8\n");
  const Result r = run_canonical(f);
  expect_one_line_error(r, f + ":7:");
  EXPECT_NE(r.stderr_text.find("abc"), std::string::npos) << r.stderr_text;
}

TEST_F(CliBadInput, NaNCell) {
  const std::string f = write("nan.csv", std::string(kHeader) + good_rows(3) + "0.03,nan,0,0,0,0,9.8\n");
  expect_one_line_error(run_canonical(f), f + ":5:");
}

TEST_F(CliBadInput, TruncatedLastLine) {
  const std::string f = write("cut.csv", std::string(kHeader) + good_rows(4) + "0.04,0.1,0.2,0");
  expect_one_line_error(run_canonical(f), f + ":6:");
}

TEST_F(CliBadInput, TruncatedLastLineIsSkippedOnRequest) {
  const std::string f = write("cut.csv", std::string(kHeader) + good_rows(200) + "2.00,0.1,0.2,0");
  const Result r = run("run --skip-bad-rows --json --config " + std::string(PDRNAV_CONFIG_DIR) + "/pdr-only.yaml --input " + f +
                       " --output " + (dir_ / "track.csv").string());
  EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
}

TEST_F(CliBadInput, UnknownSensorProfileKey) {
  const std::string profile = write("bad-profile.yaml",
                                    "name: x\ncolumns:\n  time: t\n  gyro: [gx, gy, gz]\n  accel: [ax, ay, az]\n"
                                    "axes: [x, y, z]\ngyro_units: rad/s\n");
  const std::string f = write("ok.csv", std::string(kHeader) + good_rows(3));
  const Result r = run("run --config " + std::string(PDRNAV_CONFIG_DIR) + "/pdr-only.yaml --sensor " + profile +
                       " --input " + f + " --output " + (dir_ / "track.csv").string());
  expect_one_line_error(r, profile + ":7:");
  EXPECT_NE(r.stderr_text.find("gyro_units"), std::string::npos) << r.stderr_text;
}

TEST_F(CliBadInput, UnknownConfigKeyNamesItsPath) {
  const std::string cfg = write("cfg.yaml", "version: 1\npdr:\n  detector:\n    window_s: 0.02\n    treshold: 1e5\n");
  const std::string f = write("ok.csv", std::string(kHeader) + good_rows(3));
  const Result r = run("run --config " + cfg + " --input " + f + " --output " + (dir_ / "track.csv").string());
  expect_one_line_error(r, cfg + ":5: pdr.detector.treshold");
}

TEST_F(CliBadInput, BadConfigValueNamesItsPath) {
  const std::string cfg = write("cfg.yaml", "pdr:\n  filter:\n    zupt_noise_mps: -1\n");
  const std::string f = write("ok.csv", std::string(kHeader) + good_rows(3));
  const Result r = run("run --config " + cfg + " --input " + f + " --output " + (dir_ / "track.csv").string());
  expect_one_line_error(r, cfg + ":3: pdr.filter.zupt_noise_mps");
}

TEST_F(CliBadInput, TrackWrittenBeforeAnErrorIsKept) {
  // A real walk with a broken row appended: the footfalls before it must be on disk.
  const std::string src = std::string(PDRNAV_TEST_DATA_DIR) + "/lord-3dm-gx5-25/SensorConnectData_34.csv.gz";
  const std::string broken = (dir_ / "walk34-broken.csv").string();
  ASSERT_EQ(std::system(("zcat " + src + " > " + broken + " && printf '26.5,0.1,oops\\n' >> " + broken).c_str()), 0);
  const std::string track = (dir_ / "track.csv").string();
  const Result r = run("run --config " + std::string(PDRNAV_CONFIG_DIR) + "/pdr-only.yaml --sensor lord-3dm-gx5-25 --input " +
                       broken + " --output " + track);
  expect_one_line_error(r, broken + ":5202:");
  const auto rows = pdrnav::eval::read_track_csv(track);
  EXPECT_GT(rows.size(), 15u);
}

}  // namespace
