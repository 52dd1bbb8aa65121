// The browser console's server side (docs/console.md) over real Fast DDS and real HTTP on
// loopback: the feed a page draws from, the token, the commands a page sends, the exports.
// The page itself is tested in a real browser (tests/browser/console_test.mjs).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <mutex>
#include <thread>
#include <vector>

#include "live_fixture.hpp"
#include "pdrnav/common/error.hpp"
#include "pdrnav/config/run_config.hpp"
#include "pdrnav/web/team_feed.hpp"
#include "pdrnav/web/web_console.hpp"
// Last: <resolv.h>, which it includes, defines _res, a name Eigen uses.
#include <httplib.h>

namespace pdrnav::testing {
namespace {

using namespace std::chrono_literals;

live::Footfall footfall(const std::string& walker, std::uint64_t step, double x, double y, double z = 0.5) {
  live::Footfall f;
  f.walker(walker);
  f.step(step);
  f.t(0.5 * static_cast<double>(step));
  f.x(x);
  f.y(y);
  f.z(z);
  f.heading_rad(std::numbers::pi / 2);  // walking east
  f.sigma_horizontal_m(0.25);
  f.distance_m(static_cast<double>(step));
  f.source("pdr");
  f.env_context("outdoor");
  return f;
}

// A fake node: publishes footfalls as a node would and records the commands it is sent.
class FakeNode {
 public:
  explicit FakeNode(int domain)
      : commands_([this](const live::Command& c) {
          std::lock_guard<std::mutex> lock(mutex_);
          received_.push_back(c);
        }),
        dds_(options(domain), "node") {
    footfalls_ = dds_.writer(live::LiveTopic::footfalls);
    dds_.reader(live::LiveTopic::commands, &commands_);
  }
  void publish(const live::Footfall& f) { ASSERT_TRUE(live::write_sample(footfalls_, f)); }
  // Until a console's footfall reader matched (within one process, Fast DDS does not hand a
  // late reader the transient-local history reliably; between processes the live tests cover it).
  bool wait_for_console() { return live::wait_for_reader(footfalls_, 10.0); }
  std::vector<live::Command> commands() {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }
  static live::DdsOptions options(int domain) {
    live::DdsOptions o;
    o.domain = domain;
    o.loopback = true;
    return o;
  }

 private:
  std::mutex mutex_;
  std::vector<live::Command> received_;
  live::TakingListener<live::Command> commands_;
  live::DdsParticipant dds_;
  live::fdds::DataWriter* footfalls_ = nullptr;
};

live::TeamWatcher make_watcher(int domain) {
  live::TeamWatcherOptions o;
  o.dds = FakeNode::options(domain);
  return live::TeamWatcher(o);
}

// Feeds the watcher into the feed until `done` says so (or 10 s pass).
template <class Done>
bool update_until(web::TeamFeed& feed, live::TeamWatcher& watcher, Done done) {
  for (auto end = std::chrono::steady_clock::now() + 10s; std::chrono::steady_clock::now() < end;) {
    feed.update(watcher);
    if (done()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

// Until `done` (the ServedConsole's own thread updates its feed), or 10 s.
template <class Done>
bool eventually(Done done) {
  for (auto end = std::chrono::steady_clock::now() + 10s; std::chrono::steady_clock::now() < end;) {
    if (done()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

class WebConsoleTest : public LiveTest {};

TEST_F(WebConsoleTest, AddressesTokensAndOverlayPlacement) {
  EXPECT_EQ(web::parse_http_address("8080"), std::make_pair(std::string("127.0.0.1"), 8080));
  EXPECT_EQ(web::parse_http_address("0.0.0.0:0"), std::make_pair(std::string("0.0.0.0"), 0));
  EXPECT_EQ(web::parse_http_address("[::1]:81"), std::make_pair(std::string("::1"), 81));
  EXPECT_THROW(web::parse_http_address("host:99999"), std::invalid_argument);
  EXPECT_THROW(web::parse_http_address("host:"), std::invalid_argument);
  EXPECT_THROW(web::parse_http_address("host:80x"), std::invalid_argument);
  EXPECT_TRUE(web::is_loopback_host("127.0.0.1"));
  EXPECT_TRUE(web::is_loopback_host("::1"));
  EXPECT_FALSE(web::is_loopback_host("0.0.0.0"));
  EXPECT_FALSE(web::is_loopback_host("192.168.1.5"));
  const std::string a = web::make_token(), b = web::make_token();
  EXPECT_EQ(a.size(), 32u);
  EXPECT_NE(a, b);
  // 0.001 deg of latitude is 110.6 m at 45 deg; 0.001 deg of longitude 78.8 m there.
  const geo::LocalGeodeticFrame origin({45.0, 7.0, 300.0});
  const web::MapOverlay m = web::overlay_in_frame("plan.png", {44.999, 6.999, 0.0}, {45.001, 7.001, 0.0}, origin);
  EXPECT_NEAR(m.y_south_m, -111.1, 0.5);
  EXPECT_NEAR(m.y_north_m, 111.1, 0.5);
  EXPECT_NEAR(m.x_west_m, -78.8, 0.5);
  EXPECT_NEAR(m.x_east_m, 78.8, 0.5);
}

TEST_F(WebConsoleTest, TheFeedSendsAWholePictureThenOnlyWhatIsNew) {
  start_domain(124);
  FakeNode node(124);
  auto watcher = make_watcher(124);
  web::TeamFeed feed;
  ASSERT_TRUE(node.wait_for_console());
  for (std::uint64_t s = 1; s <= 30; ++s) node.publish(footfall("red", s, static_cast<double>(s), 0.0));
  std::uint64_t seq = 0;
  std::string snapshot;
  ASSERT_TRUE(update_until(feed, watcher, [&] {
    snapshot = feed.snapshot(seq);
    return count(snapshot, "],[") == 29;  // 30 points
  })) << snapshot.substr(0, 400);
  EXPECT_EQ(snapshot.rfind("event: snapshot\ndata: {", 0), 0u);
  EXPECT_NE(snapshot.find("\"name\":\"red\""), std::string::npos);
  EXPECT_NE(snapshot.find("\"heading_deg\":90"), std::string::npos) << "compass degrees: east is 90";
  EXPECT_NE(snapshot.find("[30,30.000,0.000,0.500,90.0,0.250,15.000]"), std::string::npos);

  // New footfalls arrive as a footfalls event with only them, then a status event.
  for (std::uint64_t s = 31; s <= 32; ++s) node.publish(footfall("red", s, static_cast<double>(s), 1.0));
  std::string events;
  ASSERT_TRUE(update_until(feed, watcher, [&] {
    feed.wait(seq, events, 0ms);
    return events.find("[32,") != std::string::npos;
  }));
  EXPECT_NE(events.find("event: footfalls\ndata: {"), std::string::npos);
  EXPECT_NE(events.find("\"replace\":false,\"points\":[[31,31.000,1.000"), std::string::npos) << events;
  EXPECT_EQ(events.find("[30,"), std::string::npos) << "an old point sent again";
  EXPECT_NE(events.find("event: status\ndata: {"), std::string::npos);

  // A footfall that changes the track other than at its end (a node restarted from step 1):
  // the whole track again, marked replace.
  events.clear();
  node.publish(footfall("red", 1, -5.0, -5.0));
  ASSERT_TRUE(update_until(feed, watcher, [&] {
    feed.wait(seq, events, 0ms);
    return events.find("\"replace\":true") != std::string::npos;
  })) << events.substr(0, 400);
  EXPECT_NE(events.find("[[1,-5.000,-5.000"), std::string::npos);
  EXPECT_NE(events.find("[32,32.000,1.000"), std::string::npos);

  // Without a change, a status event still comes every period (ages and silence move on).
  events.clear();
  ASSERT_TRUE(update_until(feed, watcher, [&] {
    feed.wait(seq, events, 0ms);
    return events.find("event: status") != std::string::npos;
  }));
  EXPECT_EQ(events.find("event: footfalls"), std::string::npos);

  // A reader too far behind is told so (it gets a snapshot again).
  web::TeamFeed small(0.0, 0.0, 2);
  for (int i = 0; i < 4; ++i) small.update(watcher);
  std::uint64_t old = 0;
  std::string out;
  EXPECT_EQ(small.wait(old, out, 0ms), web::TeamFeed::Wait::behind);
  small.close();
  EXPECT_EQ(small.wait(old, out, 0ms), web::TeamFeed::Wait::closed);
}

// The console of a test: a watcher, its feed updated on a thread, and the HTTP side.
struct ServedConsole {
  ServedConsole(int domain, web::WebConsoleOptions options)
      : watcher(make_watcher(domain)), console((options.port = 0, options), watcher, feed) {
    updater = std::thread([this] {
      while (!stop) {
        feed.update(watcher);
        std::this_thread::sleep_for(20ms);
      }
    });
  }
  ~ServedConsole() {
    stop = true;
    updater.join();
    console.stop();
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", console.port());
    c.set_read_timeout(5, 0);
    return c;
  }
  live::TeamWatcher watcher;
  web::TeamFeed feed;
  web::WebConsole console;
  std::atomic<bool> stop{false};
  std::thread updater;
};

TEST_F(WebConsoleTest, TheApiNeedsTheTokenWhenThereIsOne) {
  start_domain(125);
  web::WebConsoleOptions o;
  o.token = "0123456789abcdef0123456789abcdef";
  ServedConsole c(125, o);
  EXPECT_EQ(c.console.url(), "http://127.0.0.1:" + std::to_string(c.console.port()) + "/?token=" + o.token);
  auto http = c.client();
  // The page and Leaflet are not secret; what the team is doing is.
  auto page = http.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("<html"), std::string::npos);
  EXPECT_EQ(http.Get("/leaflet/leaflet.js")->status, 200);
  EXPECT_EQ(http.Get("/api/config")->status, 401);
  EXPECT_EQ(http.Get("/api/config?token=wrong")->status, 401);
  EXPECT_EQ(http.Get("/api/config?token=" + o.token)->status, 200);
  EXPECT_EQ(http.Get("/api/config", {{"Authorization", "Bearer " + o.token}})->status, 200);
  EXPECT_EQ(http.Post("/api/command", "{\"walker\":\"red\",\"reset\":true}", "application/json")->status, 401);
  const auto config = http.Get("/api/config?token=" + o.token);
  EXPECT_NE(config->body.find("\"contexts\":[\"outdoor\",\"indoor\",\"tunnel\"]"), std::string::npos) << config->body;
  EXPECT_NE(config->body.find("\"overlay\":null"), std::string::npos);
}

TEST_F(WebConsoleTest, ThePagesActionsReachTheNodeAsCommands) {
  start_domain(126);
  FakeNode node(126);
  ServedConsole c(126, {});
  ASSERT_TRUE(c.watcher.wait_for_node(10.0));
  ASSERT_TRUE(node.wait_for_console());
  node.publish(footfall("red", 1, 0.0, 0.0, 3.5));  // on the first floor
  ASSERT_TRUE(eventually([&] { return c.feed.last_z("red").has_value(); }));
  auto http = c.client();
  auto post = [&](const std::string& body) { return http.Post("/api/command", body, "application/json"); };
  EXPECT_EQ(post("{\"walker\":\"red\",\"context\":\"indoor\"}")->status, 200);
  EXPECT_EQ(post("{\"walker\":\"red\",\"mark\":[12.5,-3]}")->status, 200);
  EXPECT_EQ(post("{\"walker\":\"*\",\"heading_deg\":90}")->status, 200);
  EXPECT_EQ(post("{\"walker\":\"red\",\"context\":\"auto\"}")->status, 200);
  // Refused with a reason, never sent.
  for (const char* bad : {"not json {", "[1,2]", "{\"context\":\"indoor\"}", "{\"walker\":\"red\"}",
                          "{\"walker\":\"red\",\"mark\":[1]}", "{\"walker\":\"red\",\"mark\":[1,\"x\"]}",
                          "{\"walker\":\"red\",\"heading_deg\":\"nan\"}", "{\"walker\":\"\",\"reset\":true}"}) {
    auto r = post(bad);
    EXPECT_EQ(r->status, 400) << bad;
    EXPECT_NE(r->body.find("\"error\":"), std::string::npos) << bad;
  }
  std::vector<live::Command> got;
  for (auto end = std::chrono::steady_clock::now() + 10s; got.size() < 4 && std::chrono::steady_clock::now() < end;) {
    std::this_thread::sleep_for(20ms);
    got = node.commands();
  }
  ASSERT_EQ(got.size(), 4u) << (got.size() > 4 ? got[4].walker().to_string() + " " + got[4].text().to_string() : "");
  EXPECT_EQ(got[0].kind(), live::CommandKind::SET_CONTEXT);
  EXPECT_EQ(got[0].text().to_string(), "indoor");
  EXPECT_EQ(got[1].kind(), live::CommandKind::MARK_POSITION);
  EXPECT_EQ(got[1].x(), 12.5);
  EXPECT_EQ(got[1].y(), -3.0);
  EXPECT_EQ(got[1].z(), 3.5) << "a click gives no height: the walker's own";
  EXPECT_EQ(got[2].kind(), live::CommandKind::SET_HEADING);
  EXPECT_EQ(got[2].walker().to_string(), "*");
  EXPECT_NEAR(got[2].heading_rad(), std::numbers::pi / 2, 1e-12);
  EXPECT_EQ(got[3].text().to_string(), "auto");
}

TEST_F(WebConsoleTest, TheEventStreamStartsWithTheWholePictureAndExportsPlaceTracksByTheOrigin) {
  start_domain(127);
  FakeNode node(127);
  web::WebConsoleOptions o;
  o.origin.emplace(geo::GeodeticPoint{45.0, 7.0, 300.0});
  ServedConsole c(127, o);
  ASSERT_TRUE(node.wait_for_console());
  for (std::uint64_t s = 1; s <= 5; ++s) node.publish(footfall("red", s, 10.0 * static_cast<double>(s), 0.0));
  node.publish(footfall("green", 1, 0.0, 5.0));
  ASSERT_TRUE(eventually([&] { return c.feed.last_z("green").has_value(); }));

  // A real SSE stream: the first event is the snapshot with both walkers' tracks.
  auto http = c.client();
  std::string stream;
  http.Get("/api/events", [&](const char* data, std::size_t n) {
    stream.append(data, n);
    return stream.find("\n\n") == std::string::npos;  // stop after the first event
  });
  ASSERT_EQ(stream.rfind("event: snapshot\n", 0), 0u) << stream.substr(0, 200);
  EXPECT_NE(stream.find("[5,50.000,0.000"), std::string::npos);
  EXPECT_NE(stream.find("\"name\":\"green\""), std::string::npos);

  auto kml = http.Get("/api/export.kml?walkers=red");
  ASSERT_EQ(kml->status, 200) << kml->body;
  EXPECT_NE(kml->get_header_value("Content-Disposition").find("pdrnav-tracks.kml"), std::string::npos);
  EXPECT_NE(kml->body.find("<name>red</name>"), std::string::npos);
  EXPECT_EQ(kml->body.find("<name>green</name>"), std::string::npos) << "only the walkers asked for";
  // 50 m east of 45 N 7 E: lon 7.000635.
  EXPECT_NE(kml->body.find("7.00063"), std::string::npos) << kml->body.substr(0, 2000);
  EXPECT_EQ(http.Get("/api/export.gpx")->status, 200);
  auto geojson = http.Get("/api/export.geojson");
  EXPECT_EQ(geojson->status, 200);
  EXPECT_NE(geojson->body.find("\"green\""), std::string::npos);
  EXPECT_EQ(http.Get("/api/export.csv")->status, 404);
  EXPECT_EQ(http.Get("/api/overlay")->status, 404);
}

TEST_F(WebConsoleTest, WithoutAnOriginAnExportSaysWhyNot) {
  start_domain(128);
  FakeNode node(128);
  ServedConsole c(128, {});
  ASSERT_TRUE(node.wait_for_console());
  node.publish(footfall("red", 1, 1.0, 1.0));
  ASSERT_TRUE(eventually([&] { return c.feed.last_z("red").has_value(); }));
  auto r = c.client().Get("/api/export.kml");
  EXPECT_EQ(r->status, 409);
  EXPECT_NE(r->body.find("cannot place red on the Earth"), std::string::npos) << r->body;
}

TEST_F(WebConsoleTest, TheDeploymentsOverlayIsServedInTheMapsFrame) {
  start_domain(129);
  const std::string yaml = path("deploy.yaml");
  std::ofstream(path("plan.png"), std::ios::binary) << "\x89PNG\r\n\x1a\n fake";
  std::ofstream(yaml) << "version: 1\norigin: {lat_deg: 45.0, lon_deg: 7.0}\nlive:\n  map_overlay:\n    image: plan.png\n"
                         "    south_west: [44.999, 6.999]\n    north_east: [45.001, 7.001]\n";
  const RunConfig config = load_run_config(yaml);
  ASSERT_TRUE(config.live.map_overlay);
  EXPECT_EQ(config.live.map_overlay->image, path("plan.png")) << "relative to the config's folder";
  web::WebConsoleOptions o;
  o.origin.emplace(*config.origin);
  const auto& m = *config.live.map_overlay;
  o.overlay = web::overlay_in_frame(m.image, m.south_west, m.north_east, *o.origin);
  ServedConsole c(129, o);
  auto http = c.client();
  auto image = http.Get("/api/overlay");
  ASSERT_EQ(image->status, 200);
  EXPECT_EQ(image->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(image->body.substr(1, 3), "PNG");
  auto cfg = http.Get("/api/config");
  EXPECT_NE(cfg->body.find("\"overlay\":{\"url\":\"/api/overlay\",\"bounds\":[[-111.1"), std::string::npos) << cfg->body;

  // Bad overlays name their key.
  auto fails = [&](const std::string& body, const std::string& message) {
    std::ofstream(yaml) << body;
    try {
      load_run_config(yaml);
      ADD_FAILURE() << "accepted: " << body;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  fails("version: 1\nlive:\n  map_overlay: {image: p.png, south_west: [1, 2], north_east: [2, 3]}\n",
        "needs the deployment's origin");
  fails("version: 1\norigin: {lat_deg: 1, lon_deg: 2}\nlive:\n  map_overlay: {image: p.png, south_west: [1, 2], "
        "north_east: [0, 3]}\n",
        "north and east of south_west");
  fails("version: 1\norigin: {lat_deg: 1, lon_deg: 2}\nlive:\n  map_overlay: {image: p.png, south_west: [91, 2], "
        "north_east: [92, 3]}\n",
        "latitude must be in [-90, 90]");
  fails("version: 1\norigin: {lat_deg: 1, lon_deg: 2}\nlive:\n  map_overlay: {south_west: [1, 2], north_east: [2, 3]}\n",
        "image");
}

// The command line: off loopback a token always; a bad address is one usage line.
TEST_F(WebConsoleTest, OffLoopbackTheConsoleMakesUpATokenAndPrintsTheAddressFirst) {
  start_domain(130);
  const CliRun open = run_cli("console --http 0.0.0.0:0 --duration 1 --no-progress --domain 130 --loopback",
                              path("console.err"));
  ASSERT_EQ(open.status, 0) << open.output;
  const std::string first = open.output.substr(0, open.output.find('\n'));
  ASSERT_EQ(first.rfind("pdrnav console: http://HOST:", 0), 0u) << first;
  const auto token = first.find("/?token=");
  ASSERT_NE(token, std::string::npos) << first;
  EXPECT_EQ(first.size() - token - 8, 32u) << first;

  // With --json, stdout is the JSON document alone; the address goes to stderr.
  const CliRun json = run_cli("console --http 127.0.0.1:0 --json --duration 1 --domain 130 --loopback", path("json.err"));
  ASSERT_EQ(json.status, 0) << json.output;
  EXPECT_EQ(json.output.rfind("{", 0), 0u) << json.output.substr(0, 200);
  std::ifstream err(path("json.err"));
  std::string line;
  std::getline(err, line);
  EXPECT_EQ(line.rfind("pdrnav console: http://127.0.0.1:", 0), 0u) << line;

  for (const char* bad : {"--http 127.0.0.1:http", "--http 127.0.0.1:70000", "--http-token abc"}) {
    const CliRun r = run_cli(std::string("console ") + bad + " --duration 1 --domain 130 --loopback");
    EXPECT_EQ(r.status, 2) << bad << ": " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("usage error"), std::string::npos) << r.output;
  }
  // An address of no interface here, and a missing Leaflet: a one-line error, exit 2.
  for (const char* bad : {"--http 203.0.113.7:8080", "--http 127.0.0.1:0 --leaflet-dir /nonexistent"}) {
    const CliRun r = run_cli(std::string("console ") + bad + " --duration 1 --domain 130 --loopback");
    EXPECT_NE(r.status, 0) << bad;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << bad << ": " << r.output;
  }
}

}  // namespace
}  // namespace pdrnav::testing
