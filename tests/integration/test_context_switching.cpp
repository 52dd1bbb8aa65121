// A replay that switches between heading aids by a --context timeline (built-in test
// plugins): the heading jumps at a switch by exactly what the aids' corrections imply, and
// the track before the first switch is bit-identical to the PDR-only run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pdrnav/eval/track_file.hpp"
#include "walk_fixture.hpp"

namespace pdrnav::testing {
namespace {

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// The first five columns (t,x,y,z,heading_deg) of a track row as text.
std::string head5(const std::string& row) {
  std::size_t pos = 0;
  for (int i = 0; i < 5; ++i) pos = row.find(',', pos) + 1;
  return row.substr(0, pos - 1);
}

double wrap180(double d) { return std::remainder(d, 360.0); }

TEST(ContextSwitching, HeadingJumpsOnlyByTheAidsCorrectionsAndPrefixIsBitIdentical) {
  const std::string dir = std::filesystem::temp_directory_path() / ("pdrnav-ctx-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string walk = data_path("lord-3dm-gx5-25/SensorConnectData_32.csv.gz");

  RunRequest plain;
  plain.config = load_run_config(config_path("pdr-only.yaml"));
  plain.profile = SensorProfile::load(config_path("sensors/lord-3dm-gx5-25.yaml"));
  plain.input = walk;
  plain.output = dir + "/plain.csv";
  run_pipeline(plain);

  RunRequest aided = plain;
  aided.config = load_run_config(config_path("examples/context-switch.yaml"));
  aided.output = dir + "/aided.csv";
  aided.context_timeline = "0:outdoor,25:indoor,45:tunnel,60:outdoor";
  const RunSummary s = run_pipeline(aided);
  EXPECT_EQ(s.context_switches, 3u);
  EXPECT_EQ(s.aids.size(), 3u);

  const auto a = lines_of(plain.output), b = lines_of(aided.output);
  ASSERT_EQ(a.size(), b.size());
  const auto ta = eval::read_track_csv(plain.output), tb = eval::read_track_csv(aided.output);
  // The LORD log's time starts at 0, so timeline times are log times.
  std::size_t before_switch = 0;
  for (std::size_t i = 0; i < ta.size(); ++i) {
    if (ta[i].t >= 25.0) break;
    EXPECT_EQ(head5(a[i + 1]), head5(b[i + 1])) << "row " << i;
    ++before_switch;
  }
  EXPECT_GT(before_switch, 15u);

  // Correction = aided - plain heading at every footfall: 0 outdoor, +5 indoor, -3 tunnel,
  // and held at -3 once "quiet" (which says nothing) is active again.
  double max_jump_excess = 0.0;
  for (std::size_t i = 0; i < ta.size(); ++i) {
    const double correction = wrap180(tb[i].heading_deg - ta[i].heading_deg);
    const double t = ta[i].t;
    const double expected = t < 25.0 ? 0.0 : t < 45.0 ? 5.0 : -3.0;
    // A switch applies at the first footfall after its time.
    if (std::abs(t - 25.0) > 1.5 && std::abs(t - 45.0) > 1.5) {
      EXPECT_NEAR(correction, expected, 2e-3) << "t " << t;
    }
    if (i > 0) {
      const double jump = wrap180(tb[i].heading_deg - tb[i - 1].heading_deg);
      const double pdr_change = wrap180(ta[i].heading_deg - ta[i - 1].heading_deg);
      const double implied = wrap180(correction - wrap180(tb[i - 1].heading_deg - ta[i - 1].heading_deg));
      max_jump_excess = std::max(max_jump_excess, std::abs(jump - pdr_change - implied));
    }
  }
  // At every footfall the track's heading moves by the PDR increment plus the change of the
  // applied correction, nothing else (printing rounds headings to 1e-3 deg).
  EXPECT_LT(max_jump_excess, 3e-3);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pdrnav::testing
