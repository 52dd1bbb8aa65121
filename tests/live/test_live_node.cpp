// pdrnav live + pdrnav replay between processes (issue 13): the node's track is the track of
// pdrnav run, bad batches are counted and never fatal, a walker that falls silent and comes
// back continues, SIGINT stops a node with its tracks flushed.
#include <signal.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <thread>

#include "live_fixture.hpp"
#include "pdrnav/io/imu_log_reader.hpp"
#include "pdrnav/io/sensor_profile_locator.hpp"
#include "pdrnav/live/dds_participant.hpp"
#include "pdrnav/live/live_messages.hpp"

namespace pdrnav::testing {
namespace {

namespace fs = std::filesystem;

std::size_t lines(const std::string& file) {
  std::ifstream in(file);
  std::size_t n = 0;
  for (std::string l; std::getline(in, l);) ++n;
  return n;
}

class LiveNodeTest : public LiveTest {};

TEST_F(LiveNodeTest, ReplayThroughTheNodeGivesTheTrackOfRun) {
  start_domain(101);
  const std::string run_config = config_copy("auto.yaml", "run");
  const std::string live_config = config_copy("auto.yaml", "live");
  const CliRun run = run_walk32(run_config);
  ASSERT_EQ(run.status, 0) << run.output;

  ChildProcess node(cli({"live", "--config", live_config, "--sensor", "lord-3dm-gx5-25", "--track-dir", path("tracks"),
                         "--duration", "60", "--json"}),
                    path("node.json"), path("node.err"));
  ChildProcess replay(cli({"replay", "--input", kWalk32, "--sensor", "lord-3dm-gx5-25", "--walker", "red", "--speed", "max",
                           "--no-progress", "--json"}),
                      path("replay.json"), path("replay.err"));
  ASSERT_TRUE(replay.wait(60)) << "the replay hung";
  ASSERT_EQ(replay.exit_code(), 0) << ChildProcess::read_file(path("replay.err"));
  EXPECT_TRUE(replay.output().find("\"matched\":true") != std::string::npos) << replay.output();
  EXPECT_EQ(json_number(replay.output(), "samples"), 14601);
  node.signal(SIGINT);
  ASSERT_TRUE(node.wait(20)) << "the node did not stop at SIGINT";
  ASSERT_EQ(node.exit_code(), 0) << ChildProcess::read_file(path("node.err"));
  EXPECT_EQ(json_number(node.output(), "footfalls"), 63) << node.output();
  EXPECT_EQ(json_number(node.output(), "samples_dropped"), 0);
  // Same samples, same per-walker unit, same rows: byte for byte.
  EXPECT_EQ(ChildProcess::read_file(path("tracks/red.csv")), ChildProcess::read_file(path("run.csv")));
}

TEST_F(LiveNodeTest, AStreamOnStdinIsNavigatedAndPublishedLikeABatchTopic) {
  start_domain(105);
  const std::string config = config_copy("pdr-only.yaml", "live");
  const CliRun run = run_walk32(config);
  ASSERT_EQ(run.status, 0) << run.output;
  // The unit's serial stream, here a pipe; the node ends with its input.
  const CliRun live = run_cli_shell("gzip -dc '" + kWalk32 + "' | timeout 60 '" PDRNAV_CLI "' live --config '" + config +
                                    "' --sensor lord-3dm-gx5-25 --input - --walker blue --track-dir '" + path("tracks") +
                                    "' --json --domain 105 --loopback 2>'" + path("live.err") + "'");
  ASSERT_EQ(live.status, 0) << ChildProcess::read_file(path("live.err"));
  EXPECT_EQ(json_number(live.output, "footfalls"), 63) << live.output;
  EXPECT_EQ(ChildProcess::read_file(path("tracks/blue.csv")), ChildProcess::read_file(path("run.csv")));
}

TEST_F(LiveNodeTest, ANodeWithOnlyListedHostsItsOwnWalkersOnASharedDomain) {
  start_domain(106);
  const std::string config = config_copy("pdr-only.yaml", "live");
  std::ofstream(config, std::ios::app) << "live:\n  walkers:\n    - name: red\n      sensor: lord-3dm-gx5-25\n";
  ChildProcess node(cli({"live", "--config", config, "--only-listed", "--duration", "60", "--json"}), path("node.json"),
                    path("node.err"));
  for (const char* walker : {"blue", "red"}) {
    const CliRun r = run_cli("replay --input '" + kWalk32 + "' --sensor lord-3dm-gx5-25 --walker " + walker +
                             " --speed max --no-progress --domain 106 --loopback");
    ASSERT_EQ(r.status, 0) << r.output;
  }
  node.signal(SIGINT);
  ASSERT_TRUE(node.wait(20));
  ASSERT_EQ(node.exit_code(), 0) << ChildProcess::read_file(path("node.err"));
  EXPECT_NE(node.output().find("\"name\":\"red\""), std::string::npos) << node.output();
  EXPECT_EQ(node.output().find("\"name\":\"blue\""), std::string::npos) << "hosted another node's walker";
  EXPECT_EQ(json_number(node.output(), "footfalls"), 63);
}

// A publisher of hand-made batches, in this process.
class BatchSender {
 public:
  explicit BatchSender(int domain) : dds_(options(domain), "replay"), writer_(dds_.writer(live::LiveTopic::imu)) {}
  bool wait_for_node() { return live::wait_for_reader(writer_, 20); }
  void send(const live::ImuBatch& b) { ASSERT_TRUE(live::write_sample(writer_, b)); }
  void settle() { writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0)); }

 private:
  static live::DdsOptions options(int domain) {
    live::DdsOptions o;
    o.domain = domain;
    o.loopback = true;
    return o;
  }
  live::DdsParticipant dds_;
  live::fdds::DataWriter* writer_;
};

std::vector<ImuSample> walk32(std::size_t first, std::size_t count) {
  ImuLogReader reader(kWalk32, load_sensor_profile("lord-3dm-gx5-25"));
  std::vector<ImuSample> out;
  ImuSample s;
  for (std::size_t i = 0; reader.next(s) && out.size() < count; ++i)
    if (i >= first) out.push_back(s);
  return out;
}

TEST_F(LiveNodeTest, MalformedBatchesAreCountedAndTheWalkerGoesOn) {
  start_domain(102);
  ChildProcess node(cli({"live", "--config", config_copy("pdr-only.yaml", "live"), "--sensor", "lord-3dm-gx5-25",
                         "--duration", "60", "--json"}),
                    path("node.json"), path("node.err"));
  BatchSender sender(102);
  ASSERT_TRUE(sender.wait_for_node());
  const std::vector<ImuSample> samples = walk32(0, 6000);
  std::uint64_t seq = 0;
  for (std::size_t i = 0; i < samples.size(); i += 20) {
    std::vector<ImuSample> part(samples.begin() + i, samples.begin() + std::min(samples.size(), i + 20));
    live::ImuBatch b = live::make_batch("blue", ++seq, part);
    if (i == 2000) b.samples()[3].gyro()[1] = std::nan("");                 // non-finite: dropped
    if (i == 2400) b.samples()[5].accel()[0] = INFINITY;                     // non-finite: dropped
    if (i == 3000) std::swap(b.samples()[2], b.samples()[9]);                // time going backwards
    if (i == 3600) ++seq;                                                    // a lost batch
    sender.send(b);
  }
  sender.send(live::make_batch("", 1, walk32(0, 20)));  // no walker name: rejected, counted
  sender.settle();
  node.signal(SIGINT);
  ASSERT_TRUE(node.wait(20)) << "the node did not stop";
  ASSERT_EQ(node.exit_code(), 0) << ChildProcess::read_file(path("node.err"));
  const std::string json = node.output();
  EXPECT_EQ(json_number(json, "batches_rejected"), 1) << json;
  EXPECT_EQ(json_number(json, "samples_received"), 6000) << json;
  EXPECT_EQ(json_number(json, "samples_dropped"), 2) << json;  // the two non-finite
  EXPECT_GE(json_number(json, "time_reversals"), 1) << json;   // the core's timing guard saw the swap
  EXPECT_EQ(json_number(json, "batches_lost"), 1) << json;
  EXPECT_GE(json_number(json, "footfalls"), 20) << json;  // 30 s of walking, still tracked
  EXPECT_NE(ChildProcess::read_file(path("node.err")).find("non-finite"), std::string::npos);
}

TEST_F(LiveNodeTest, AWalkerThatFallsSilentAndComesBackContinuesItsTrack) {
  start_domain(103);
  const std::string config = config_copy("pdr-only.yaml", "live");
  const CliRun run = run_cli("run --config '" + config + "' --input '" + kWalk32 +
                             "' --sensor lord-3dm-gx5-25 --no-progress --json --output ''");
  ASSERT_EQ(run.status, 0) << run.output;
  const double run_distance = json_number(run.output, "distance_m");

  ChildProcess node(cli({"live", "--config", config, "--sensor", "lord-3dm-gx5-25", "--track-dir", path("tracks"),
                         "--duration", "60", "--json"}),
                    path("node.json"), path("node.err"));
  BatchSender sender(103);
  ASSERT_TRUE(sender.wait_for_node());
  const std::vector<ImuSample> all = walk32(0, 1u << 30);
  std::uint64_t seq = 0;
  auto send_range = [&](std::size_t from, std::size_t to) {
    for (std::size_t i = from; i < to; i += 20) {
      std::vector<ImuSample> part(all.begin() + i, all.begin() + std::min(to, i + 20));
      sender.send(live::make_batch("green", ++seq, part));
    }
    sender.settle();
  };
  send_range(0, all.size() / 2);
  std::this_thread::sleep_for(std::chrono::seconds(2));  // the unit is silent (a radio shadow)
  send_range(all.size() / 2, all.size());
  node.signal(SIGINT);
  ASSERT_TRUE(node.wait(20));
  ASSERT_EQ(node.exit_code(), 0) << ChildProcess::read_file(path("node.err"));
  // One walker, one track: the gap is a gap, not a new track (and not a reset).
  EXPECT_EQ(json_number(node.output(), "footfalls"), json_number(run.output, "footfalls")) << node.output();
  EXPECT_NEAR(json_number(node.output(), "distance_m"), run_distance, 1e-6 * run_distance);
  EXPECT_EQ(lines(path("tracks/green.csv")), json_number(run.output, "footfalls") + 1);
}

TEST_F(LiveNodeTest, SigintStopsANodeWithItsTracksFlushed) {
  start_domain(104);
  ChildProcess node(cli({"live", "--config", config_copy("pdr-only.yaml", "live"), "--sensor", "lord-3dm-gx5-25",
                         "--track-dir", path("tracks"), "--json"}),
                    path("node.json"), path("node.err"));
  ChildProcess replay(cli({"replay", "--input", kWalk32, "--sensor", "lord-3dm-gx5-25", "--walker", "red", "--speed", "4",
                           "--no-progress"}),
                      path("replay.out"), path("replay.err"));
  std::this_thread::sleep_for(std::chrono::seconds(6));  // about 20 s of the walk
  node.signal(SIGINT);
  ASSERT_TRUE(node.wait(20)) << "the node did not stop at SIGINT";
  EXPECT_EQ(node.exit_code(), 0) << ChildProcess::read_file(path("node.err"));
  const double footfalls = json_number(node.output(), "footfalls");
  EXPECT_GT(footfalls, 5) << node.output();
  EXPECT_LT(footfalls, 63);
  // Every footfall the node made is in its file, whole rows only.
  EXPECT_EQ(lines(path("tracks/red.csv")), footfalls + 1);
  const std::string csv = ChildProcess::read_file(path("tracks/red.csv"));
  EXPECT_EQ(csv.back(), '\n');
  replay.signal(SIGINT);
  EXPECT_TRUE(replay.wait(20)) << "the replay did not stop at SIGINT";
}

}  // namespace
}  // namespace pdrnav::testing
