// `pdrnav` on hostile inputs (issue 10): each gets a one-line error naming the file (and the
// line), a non-zero exit, and never a hang: a FIFO where a file belongs, data glued after a
// gzip stream, a ground-control point at 1e308.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <zlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_runner.hpp"
#include "pdrnav/eval/ground_truth.hpp"
#include "scratch_dir_test.hpp"

namespace {

namespace fs = std::filesystem;
using pdrnav::testing::CliRun;
using pdrnav::testing::run_cli_shell;

class CliHostileInput : public pdrnav::testing::ScratchDirTest {
 protected:
  // With a deadline: a run that blocks on a FIFO fails the test (exit 124) instead of hanging it.
  static CliRun run(const std::string& args) {
    return run_cli_shell("timeout -s KILL 60 '" + std::string(PDRNAV_CLI) + "' " + args + " 2>&1 >/dev/null");
  }
  static void expect_one_line_error(const CliRun& r, const std::string& where) {
    EXPECT_NE(r.status, 0) << r.output;
    EXPECT_NE(r.status, -1) << "killed (hang or crash): " << r.output;
    EXPECT_NE(r.output.find(where), std::string::npos) << r.output;
    ASSERT_FALSE(r.output.empty());
    EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << "more than one line: " << r.output;
  }
  // Still, canonical columns with a magnetometer, 100 Hz.
  static std::string still_log(int n) {
    std::string s = "t,gx,gy,gz,ax,ay,az,mx,my,mz\n";
    char line[160];
    for (int k = 0; k < n; ++k) {
      std::snprintf(line, sizeof line, "%.3f,0.001,-0.002,0.0005,0.01,0.02,9.81,20,1,-40\n", 0.01 * k);
      s += line;
    }
    return s;
  }
  std::string write_gz(const std::string& name, const std::string& text, const std::string& tail) {
    const std::string path = (dir_ / name).string();
    gzFile gz = gzopen(path.c_str(), "wb");
    gzwrite(gz, text.data(), static_cast<unsigned>(text.size()));
    gzclose(gz);
    std::ofstream(path, std::ios::binary | std::ios::app) << tail;
    return path;
  }
};

TEST_F(CliHostileInput, GarbageAfterTheGzipStreamIsAnError) {
  const std::string log = write_gz("walk.csv.gz", still_log(300), "0.3,1,2,3,4,5,6,7,8,9\nrest of a second file\n");
  const CliRun r = run("run --config '" + std::string(PDRNAV_CONFIG_DIR) + "/pdr-only.yaml' --input '" + log +
                       "' --output '" + (dir_ / "track.csv").string() + "'");
  expect_one_line_error(r, log + ": unexpected data after the gzip stream");
}

TEST_F(CliHostileInput, AFifoAsTheConfigurationIsRefusedNotWaitedOn) {
  const std::string fifo = (dir_ / "config.yaml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string log = write("walk.csv", still_log(300));
  const CliRun r = run("run --config '" + fifo + "' --input '" + log + "' --output '" + (dir_ / "track.csv").string() + "'");
  expect_one_line_error(r, fifo + ": cannot open configuration file: not a regular file");
}

TEST_F(CliHostileInput, AFifoAsTheCalibrationFileIsIgnoredWithAWarning) {
  // The module opened the FIFO for reading and waited for a writer forever.
  std::ifstream in(std::string(PDRNAV_CONFIG_DIR) + "/outdoor-trail.yaml");
  std::stringstream config;
  config << in.rdbuf();
  write("trail.yaml", config.str());
  const std::string fifo = (dir_ / "mag-calibration.yaml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string log = write("walk.csv", still_log(300));
  const CliRun r = run("run --config '" + (dir_ / "trail.yaml").string() + "' --input '" + log + "' --output '" +
                       (dir_ / "track.csv").string() + "'");
  EXPECT_NE(r.status, -1) << "killed (hang or crash): " << r.output;
  EXPECT_NE(r.output.find(fifo + ": corrupt: not a regular file"), std::string::npos) << r.output;
}

TEST_F(CliHostileInput, AGcpAt1e308IsAnErrorNotANullDistance) {
  const std::string data = std::string(PDRNAV_TEST_DATA_DIR) + "/lord-3dm-gx5-25/SensorConnectData_31";
  const auto truth = pdrnav::eval::read_gcp_ground_truth(data + "_GCP.csv", data + "_strideIndex_timestamp_gcpX_gcpY.csv");
  std::ofstream track(dir_ / "track.csv");
  track.precision(17);
  track << "t,x,y,z,heading_deg,step_length_m\n";
  for (const auto& s : truth) track << s.t << ',' << s.x << ',' << s.y << ",0,0,0.7\n";
  track.close();
  std::ifstream in(data + "_GCP.csv");
  std::string gcp, line;
  for (int n = 1; std::getline(in, line); ++n) gcp += (n == 3 ? "1,1e308,0.0180" : line) + "\n";
  const std::string gcp_path = write("walk_GCP.csv", gcp);
  fs::copy_file(data + "_strideIndex_timestamp_gcpX_gcpY.csv", dir_ / "walk_strideIndex_timestamp_gcpX_gcpY.csv");
  const CliRun r = run("evaluate '" + (dir_ / "track.csv").string() + "' --gcp '" + gcp_path + "' --json");
  expect_one_line_error(r, gcp_path + ":3: column 'gcp_x_m': '1e308' is not a plausible coordinate");
}

}  // namespace
