// The progress bar on a terminal (issue 12): it shows an ETA, and a log line printed during a
// run (here the magnetometer module's calibration lines, -v) never shares a line with it.
// The terminal is a real pseudo-terminal from util-linux's `script` (Debian's essential bsdutils).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "cli_runner.hpp"
#include "scratch_dir_test.hpp"

namespace pdrnav::testing {
namespace {

class CliProgress : public ScratchDirTest {};

TEST_F(CliProgress, LogLinesNeverShareALineWithTheBarWhichShowsAnEta) {
  const std::string sim = (dir_ / "sim").string();
  ASSERT_EQ(run_cli("simulate --scenario '" + std::string(PDRNAV_CONFIG_DIR) + "/scenarios/trail.yaml' --output '" + sim +
                    "' --seed 1 --no-progress")
                .status,
            0);
  // Four trails back to back: a run of a few seconds, with calibrations all along.
  const std::string imu = (dir_ / "trail4.csv").string();
  ASSERT_EQ(run_cli("convert --input '" + sim + "/imu.csv' --output '" + imu + "' --repeat 4 --no-progress").status, 0);
  std::filesystem::copy_file(std::string(PDRNAV_CONFIG_DIR) + "/outdoor-trail.yaml", dir_ / "outdoor-trail.yaml");
  const std::string run = std::string("'") + PDRNAV_CLI + "' run --config '" + (dir_ / "outdoor-trail.yaml").string() +
                          "' --input '" + imu + "' --output '" + (dir_ / "track.csv").string() +
                          "' --site 32.9645,-116.5785,1500,2025-10-01 -v";
  const std::string log = (dir_ / "tty.log").string();
  const CliRun r = run_cli_shell("script -qec \"" + run + "\" '" + log + "' > /dev/null 2>&1");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(log, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string tty = ss.str();
  std::size_t log_lines = 0, eta = 0;
  std::istringstream lines(tty);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("ETA ") != std::string::npos) ++eta;
    const auto at = line.find("pdrnav: ");
    if (at == std::string::npos) continue;
    ++log_lines;
    // What is left on this terminal line before the message, after the last carriage return
    // and erase-line, must be nothing: the bar was wiped first.
    std::string before = line.substr(0, at);
    before = before.substr(before.rfind('\r') == std::string::npos ? 0 : before.rfind('\r') + 1);
    for (std::string::size_type k; (k = before.find("\x1b[K")) != std::string::npos;) before.erase(k, 3);
    EXPECT_EQ(before.find_first_not_of(" \t"), std::string::npos) << "a log line shares the bar's line: " << line;
  }
  EXPECT_GT(log_lines, 3u) << tty.substr(0, 2000);
  EXPECT_GT(eta, 0u) << "the bar never showed an ETA";
}

}  // namespace
}  // namespace pdrnav::testing
