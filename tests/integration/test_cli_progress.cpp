// The progress bar on a terminal (issue 12): it shows an ETA, and a log line printed during a
// run (here the magnetometer module's calibration lines, -v) never shares a line with it.
// The terminal is a real pseudo-terminal (forkpty), pdrnav's stdout and stderr both on it.
#include <gtest/gtest.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <sstream>
#include <string>
#include <optional>
#include <vector>

#include "cli_runner.hpp"
#include "scratch_dir_test.hpp"

namespace pdrnav::testing {
namespace {

// Runs pdrnav with `args` on a new pseudo-terminal; what it wrote there, and its exit status
// (-1 if it did not exit normally). nullopt when this machine has no pseudo-terminals (a
// chroot without devpts).
std::optional<CliRun> run_on_terminal(const std::vector<std::string>& args) {
  int master = -1;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, nullptr);
  if (pid < 0) return std::nullopt;
  if (pid == 0) {
    std::vector<char*> argv;
    static std::string cli = PDRNAV_CLI;
    argv.push_back(cli.data());
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(cli.c_str(), argv.data());
    ::_exit(127);
  }
  CliRun r;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(master, buf, sizeof buf);
    if (n > 0) {
      r.output.append(buf, static_cast<std::size_t>(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;  // EIO once the child has closed the terminal
    }
  }
  ::close(master);
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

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
  const auto r = run_on_terminal({"run", "--config", (dir_ / "outdoor-trail.yaml").string(), "--input", imu, "--output",
                                   (dir_ / "track.csv").string(), "--site", "32.9645,-116.5785,1500,2025-10-01", "-v"});
  if (!r) GTEST_SKIP() << "no pseudo-terminal on this machine (devpts not mounted)";
  ASSERT_EQ(r->status, 0) << r->output;
  const std::string& tty = r->output;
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
