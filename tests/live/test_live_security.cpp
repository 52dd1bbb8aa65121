// DDS Security (issue 13): a secured node and its secured peers talk; a participant without a
// certificate on the same domain neither reads a walker's position nor injects a command.
#include <signal.h>

#include <atomic>
#include <chrono>
#include <thread>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "live_fixture.hpp"
#include "pdrnav/live/dds_participant.hpp"
#include "pdrnav/live/live_messages.hpp"

namespace pdrnav::testing {
namespace {

class FootfallCounter : public live::fdds::DataReaderListener {
 public:
  void on_data_available(live::fdds::DataReader* reader) override {
    live::Footfall f;
    live::fdds::SampleInfo info;
    while (reader->take_next_sample(&f, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) ++count;
  }
  std::atomic<int> count{0};
};

live::DdsOptions options(int domain, const std::string& pki = "") {
  live::DdsOptions o;
  o.domain = domain;
  o.loopback = true;
  o.secure = !pki.empty();
  o.pki_dir = pki;
  return o;
}

class LiveSecurityTest : public LiveTest {};

TEST_F(LiveSecurityTest, OnlyCertifiedParticipantsReadPositionsAndSendCommands) {
  start_domain(111);
  const std::string pki = path("pki");
  const CliRun made = run_cli_shell("bash '" PDRNAV_SOURCE_DIR "/tools/make-test-pki.sh' '" + pki + "' 2>&1");
  ASSERT_EQ(made.status, 0) << made.output;

  const std::vector<std::string> secure = {"--secure", "--pki", pki};
  auto with = [](std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  ChildProcess node(with(cli({"live", "--config", config_copy("auto.yaml", "live"), "--sensor", "lord-3dm-gx5-25",
                              "--track-dir", path("tracks"), "--duration", "90", "--json"}),
                         secure),
                    path("node.json"), path("node.err"));

  // A certified console, and an intruder without a certificate, in this process.
  live::DdsParticipant console(options(111, pki), "console");
  FootfallCounter certified, intruder_heard;
  console.reader(live::LiveTopic::footfalls, &certified);
  live::DdsParticipant intruder(options(111), "console");
  intruder.reader(live::LiveTopic::footfalls, &intruder_heard);
  live::fdds::DataWriter* injector = intruder.writer(live::LiveTopic::commands);

  ChildProcess replay(with(cli({"replay", "--input", kWalk32, "--sensor", "lord-3dm-gx5-25", "--walker", "red", "--speed",
                                "10", "--no-progress", "--json"}),
                           secure),
                      path("replay.json"), path("replay.err"));
  // The intruder keeps ordering every walker indoors while the walk is replayed.
  live::Command c;
  c.walker("*");
  c.kind(live::CommandKind::SET_CONTEXT);
  c.text("indoor");
  c.issuer("intruder");
  for (int i = 0; i < 200 && replay.running() && !replay.wait(0.05); ++i) live::write_sample(injector, c);
  ASSERT_TRUE(replay.wait(60)) << "the secured replay hung";
  ASSERT_EQ(replay.exit_code(), 0) << ChildProcess::read_file(path("replay.err"));
  EXPECT_NE(replay.output().find("\"matched\":true"), std::string::npos) << "the secured replay found no secured node";
  std::this_thread::sleep_for(std::chrono::seconds(1));
  node.signal(SIGINT);
  ASSERT_TRUE(node.wait(20));
  ASSERT_EQ(node.exit_code(), 0) << ChildProcess::read_file(path("node.err"));

  EXPECT_EQ(json_number(node.output(), "footfalls"), 63) << node.output();
  EXPECT_EQ(certified.count.load(), 63) << "the certified console missed footfalls";
  EXPECT_EQ(intruder_heard.count.load(), 0) << "a participant without a certificate read positions";
  live::fdds::PublicationMatchedStatus matched;
  injector->get_publication_matched_status(matched);
  EXPECT_EQ(matched.total_count, 0) << "the intruder's command writer matched the secured node";
  // Its commands never reached a walker: no footfall is indoors.
  const std::string track = ChildProcess::read_file(path("tracks/red.csv"));
  ASSERT_FALSE(track.empty());
  EXPECT_EQ(track.find(",indoor"), std::string::npos);
}

}  // namespace
}  // namespace pdrnav::testing
