// pdrnav console and pdrnav command against a live node (issue 13): a console started after
// the walk still gets the whole track, equal to pdrnav run's; a walker whose unit stops is
// shown silent; an operator's command switches the context at the next footfall.
#include <signal.h>

#include <chrono>
#include <cmath>
#include <sstream>
#include <thread>

#include "live_fixture.hpp"

namespace pdrnav::testing {
namespace {

// The walker's footfalls in a console's --json --footfalls document, in order.
struct ConsoleFootfall {
  double step = 0, t = 0, x = 0, y = 0, heading_deg = 0;
  std::string source, context;
};
std::string text_after(const std::string& json, std::size_t at, const std::string& key) {
  const auto k = json.find("\"" + key + "\":\"", at);
  if (k == std::string::npos) return "";
  const auto b = k + key.size() + 4;
  return json.substr(b, json.find('"', b) - b);
}
std::vector<ConsoleFootfall> console_track(const std::string& json) {
  std::vector<ConsoleFootfall> v;
  const auto track = json.find("\"track\":[");
  if (track == std::string::npos) return v;
  const auto end = json.find(']', track);
  for (auto at = json.find("{\"step\":", track); at != std::string::npos && at < end; at = json.find("{\"step\":", at + 1)) {
    const std::string one = json.substr(at, json.find('}', at) - at + 1);
    ConsoleFootfall f;
    f.step = json_number(one, "step");
    f.t = json_number(one, "t");
    f.x = json_number(one, "x");
    f.y = json_number(one, "y");
    f.heading_deg = json_number(one, "heading_deg");
    f.source = text_after(one, 0, "source");
    f.context = text_after(one, 0, "context");
    v.push_back(f);
  }
  return v;
}

// Rows of a track CSV: t, x, y, heading_deg (the first columns of every track).
std::vector<std::array<double, 5>> csv_rows(const std::string& text) {
  std::vector<std::array<double, 5>> rows;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::array<double, 5> r{};
    std::istringstream l(line);
    std::string cell;
    for (double& v : r) {
      std::getline(l, cell, ',');
      v = std::stod(cell);
    }
    rows.push_back(r);
  }
  return rows;
}

class LiveConsoleTest : public LiveTest {
 protected:
  // Consoles listen 3 s: a participant started just after another one of this host left can
  // take a few seconds to be met (measured: 1 in 10 missed a node within 1 s, none in 3 s).
  CliRun console(double seconds, const std::string& extra = "") {
    return run_cli("console --json --duration " + std::to_string(seconds) + " --domain " + domain_ + " --loopback " + extra,
                   path("console.err"));
  }
};

TEST_F(LiveConsoleTest, AConsoleStartedAfterTheWalkGetsTheWholeTrackOfRun) {
  start_domain(121);
  const std::string run_config = config_copy("auto.yaml", "run");
  const CliRun run = run_walk32(run_config);
  ASSERT_EQ(run.status, 0) << run.output;
  ChildProcess node(cli({"live", "--config", config_copy("auto.yaml", "live"), "--sensor", "lord-3dm-gx5-25", "--duration",
                         "60"}),
                    path("node.out"), path("node.err"));
  ChildProcess replay(cli({"replay", "--input", kWalk32, "--sensor", "lord-3dm-gx5-25", "--walker", "red", "--speed", "max",
                           "--no-progress"}),
                      path("replay.out"), path("replay.err"));
  ASSERT_TRUE(replay.wait(60));
  ASSERT_EQ(replay.exit_code(), 0) << ChildProcess::read_file(path("replay.err"));

  const auto expected = csv_rows(ChildProcess::read_file(path("run.csv")));
  ASSERT_EQ(expected.size(), 63u);
  // Twice: a console that restarts loses nothing either.
  for (int attempt = 0; attempt < 2; ++attempt) {
    const CliRun c = console(3.0, "--footfalls");
    ASSERT_EQ(c.status, 0) << ChildProcess::read_file(path("console.err"));
    EXPECT_EQ(json_number(c.output, "footfalls"), 63) << c.output;
    const auto track = console_track(c.output);
    ASSERT_EQ(track.size(), expected.size());
    for (std::size_t i = 0; i < track.size(); ++i) {
      EXPECT_EQ(track[i].step, static_cast<double>(i + 1));
      // The CSV has 4 decimals (3 for the heading); the messages carry the doubles.
      EXPECT_NEAR(track[i].t, expected[i][0], 1e-4) << i;
      EXPECT_NEAR(track[i].x, expected[i][1], 1e-4) << i;
      EXPECT_NEAR(track[i].y, expected[i][2], 1e-4) << i;
      EXPECT_NEAR(track[i].heading_deg, expected[i][4], 1e-3) << i;
    }
  }
}

TEST_F(LiveConsoleTest, AWalkerWhoseUnitStopsIsShownSilent) {
  start_domain(122);
  ChildProcess node(cli({"live", "--config", config_copy("pdr-only.yaml", "live"), "--sensor", "lord-3dm-gx5-25",
                         "--duration", "60"}),
                    path("node.out"), path("node.err"));
  ChildProcess replay(cli({"replay", "--input", kWalk32, "--sensor", "lord-3dm-gx5-25", "--walker", "red", "--speed", "2",
                           "--no-progress"}),
                      path("replay.out"), path("replay.err"));
  std::this_thread::sleep_for(std::chrono::seconds(3));
  const CliRun walking = console(3.0);
  ASSERT_EQ(walking.status, 0) << ChildProcess::read_file(path("console.err"));
  EXPECT_NE(walking.output.find("\"silent\":false"), std::string::npos) << walking.output;
  replay.signal(SIGKILL);  // the foot unit dies mid-walk
  ASSERT_TRUE(replay.wait(5));
  // Silent within the stated 3 s plus a status period: the console judges at the end of its
  // 3 s, 4 s after the kill.
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const CliRun stopped = console(3.0);
  ASSERT_EQ(stopped.status, 0);
  EXPECT_NE(stopped.output.find("\"silent\":true"), std::string::npos) << stopped.output;
  EXPECT_GT(json_number(stopped.output, "footfalls"), 3) << stopped.output;
  // The node says so too (live.silent_after_s, 3 s by default), in its log and the status.
  EXPECT_NE(ChildProcess::read_file(path("node.err")).find("walker red: silent: no sample for"), std::string::npos)
      << ChildProcess::read_file(path("node.err"));
}

TEST_F(LiveConsoleTest, AContextCommandSwitchesTheNextFootfall) {
  start_domain(123);
  // Outdoors a quiet aid, indoors one that speaks at once (+5 deg): the source shows the switch.
  ChildProcess node(cli({"live", "--config", kLiveConfigDir + "/examples/context-switch.yaml", "--sensor", "lord-3dm-gx5-25",
                         "--duration", "60"}),
                    path("node.out"), path("node.err"));
  ChildProcess replay(cli({"replay", "--input", kWalk32, "--sensor", "lord-3dm-gx5-25", "--walker", "red", "--speed", "3",
                           "--no-progress"}),
                      path("replay.out"), path("replay.err"));
  std::this_thread::sleep_for(std::chrono::seconds(5));  // 15 s of the walk
  const CliRun before = console(3.0);
  const double n_before = json_number(before.output, "footfalls");
  ASSERT_GT(n_before, 3) << before.output;
  const CliRun cmd = run_cli("command --walker red --context indoor --domain " + domain_ + " --loopback");
  ASSERT_EQ(cmd.status, 0) << cmd.output;
  const CliRun after = console(3.0);
  const double n_after = json_number(after.output, "footfalls");
  ASSERT_TRUE(replay.wait(60));
  const CliRun end = console(3.0, "--footfalls");
  const auto track = console_track(end.output);
  ASSERT_EQ(track.size(), 63u) << end.output;
  std::size_t k = 0;
  while (k < track.size() && track[k].context != "indoor") ++k;
  ASSERT_LT(k, track.size()) << "the command never took effect";
  EXPECT_GT(k + 1, n_before) << "switched before the command was sent";
  EXPECT_LE(k + 1, n_after + 2) << "not at the next footfall";
  for (std::size_t i = 0; i < k; ++i) EXPECT_EQ(track[i].context, "outdoor") << i;
  for (std::size_t i = k; i < track.size(); ++i) {
    EXPECT_EQ(track[i].context, "indoor") << i;
    EXPECT_EQ(track[i].source, "plus5") << i;  // the indoor aid, from the first indoor footfall
  }
  EXPECT_NE(end.output.find("\"context_automatic\":false"), std::string::npos);
}

}  // namespace
}  // namespace pdrnav::testing
