// What a node or a console does with a sample another participant sent (anyone on the domain
// can write one): the checks the fuzz targets fuzz_live_messages and fuzz_console_command
// found wanting (tests/fuzz/regressions/), here as plain tests of the Release suite. No DDS
// traffic: the type support and the checks are called as a DataReader's listener calls them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pdrnav/live/live_messages.hpp"
#include "pdrnav/live/team_tracks.hpp"
#include "pdrnav/live/wire_types.hpp"
#include "pdrnav/web/console_command.hpp"
#include "pdrnav/web/team_feed.hpp"

namespace pdrnav::live {
namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<unsigned char> bytes_of(ImuBatch b) {
  ImuBatchPubSubType type;
  SerializedPayload_t p(type.getSerializedSizeProvider(&b)());
  EXPECT_TRUE(type.serialize(&b, &p));
  return {p.data, p.data + p.length};
}

ImuBatch batch(std::size_t samples, bool has_mag) {
  ImuBatch b;
  b.walker("red");
  b.batch_seq(7);
  b.has_mag(has_mag);
  for (std::size_t i = 0; i < samples; ++i) {
    ImuSampleData d;
    d.t(0.005 * static_cast<double>(i));
    d.accel({0.0, 0.0, 9.81});
    b.samples().push_back(d);
  }
  return b;
}

// A boolean byte of 2 made the generated deserialize throw fastcdr's BadParamException on Fast
// DDS's own thread: the reader's process aborted. The wire type says false instead and leaves
// an empty sample, whose empty name every reader refuses.
TEST(WireChecks, AnUndecodableSampleIsRefusedNotThrown) {
  const auto with = bytes_of(batch(3, true)), without = bytes_of(batch(3, false));
  ASSERT_EQ(with.size(), without.size());
  std::size_t differing = 0, at = 0;
  for (std::size_t i = 0; i < with.size(); ++i)
    if (with[i] != without[i]) ++differing, at = i;
  ASSERT_EQ(differing, 1u);  // has_mag's byte
  std::vector<unsigned char> bad = with;
  bad[at] = 2;

  ImuBatchWireType type;
  ImuBatch sample = batch(5, true);  // a listener reuses its sample: the old one must not stay
  SerializedPayload_t payload(static_cast<std::uint32_t>(bad.size()));
  std::memcpy(payload.data, bad.data(), bad.size());
  payload.length = static_cast<std::uint32_t>(bad.size());
  bool ok = true;
  EXPECT_NO_THROW(ok = type.deserialize(&payload, &sample));
  EXPECT_FALSE(ok);
  EXPECT_EQ(sample.walker().to_string(), "");
  EXPECT_TRUE(sample.samples().empty());
  EXPECT_FALSE(walker_name_problem(sample.walker().to_string()).empty());

  // The good bytes still decode.
  std::memcpy(payload.data, with.data(), with.size());
  EXPECT_TRUE(type.deserialize(&payload, &sample));
  EXPECT_EQ(sample.walker().to_string(), "red");
  EXPECT_EQ(sample.samples().size(), 3u);
}

TEST(WireChecks, ABatchOverTheIdlBoundKeepsItsFirst256Samples) {
  const BatchCheck c = check_batch(batch(300, false));
  EXPECT_EQ(c.samples.size(), 256u);
  EXPECT_EQ(c.dropped, 44u);
  EXPECT_EQ(c.why, "more than 256 samples in a batch");
  EXPECT_DOUBLE_EQ(c.samples.back().t, 0.005 * 255);
}

TEST(WireChecks, NamesAndContextsAreUtf8TextWithoutControlCharacters) {
  EXPECT_EQ(text_problem("Gruppe Süd"), "");
  EXPECT_EQ(text_problem("red\x1b[2J"), "a control character");
  EXPECT_EQ(text_problem("red\x7f"), "a control character");
  EXPECT_EQ(text_problem("red\xc2\x9b" "2J"), "a control character");  // C1 CSI
  EXPECT_EQ(text_problem("red\xff"), "not UTF-8");
  EXPECT_EQ(walker_name_problem("red"), "");
  EXPECT_EQ(walker_name_problem("red\n"), "a walker name with a control character");
}

TEST(WireChecks, ACommandANodeCannotApplyIsRefusedWithItsReason) {
  // Each case changes a good mark command; "" = accepted.
  struct Case {
    std::function<void(Command&)> change;
    const char* problem;
  };
  const Case cases[] = {
      {[](Command&) {}, ""},
      {[](Command& c) { c.x(kNaN); }, "a mark that is not finite"},  // stayed in every later footfall
      {[](Command& c) { c.x(1e300); }, "a mark farther than 1e7 m from the start"},
      {[](Command& c) { c.kind(CommandKind::SET_HEADING), c.heading_rad(std::numeric_limits<double>::infinity()); },
       "a heading that is not finite"},
      {[](Command& c) { c.kind(CommandKind::SET_CONTEXT), c.text(""); }, "a context command without a context"},
      {[](Command& c) { c.kind(CommandKind::SET_CONTEXT), c.text("indoor\r"); }, "a context with a control character"},
      {[](Command& c) { c.kind(static_cast<CommandKind>(9)); }, "an unknown command kind 9"},
      {[](Command& c) { c.kind(CommandKind::RESET), c.walker("*"); }, ""},
      {[](Command& c) { c.walker("red\x1b"); }, "a walker name with a control character"},
  };
  for (const Case& k : cases) {
    Command c;
    c.walker("red");
    c.kind(CommandKind::MARK_POSITION);
    c.x(12.0);
    c.y(-3.0);
    k.change(c);
    EXPECT_EQ(command_problem(c), k.problem);
  }
}

TEST(WireChecks, CompassDegreesOfAnyHeadingAreWithinATurn) {
  EXPECT_DOUBLE_EQ(compass_deg(-1e-20), 0.0);  // was 360
  EXPECT_DOUBLE_EQ(compass_deg(-std::numbers::pi / 2), 270.0);
  const double far = compass_deg(1e307);  // was NaN: 1e307 * 180 overflowed
  EXPECT_TRUE(far >= 0.0 && far < 360.0) << far;
}

// The page's POINT: a footfall with NaN made the page drop every event that held it; one with
// 1e300 was cut at 160 bytes into invalid JSON.
TEST(WireChecks, APointForThePageIsNumbersOrNothing) {
  Footfall f;
  f.walker("red");
  f.step(3);
  f.x(1.5);
  std::string out;
  EXPECT_TRUE(web::append_point(out, f));
  EXPECT_EQ(out, "[3,1.500,0.000,0.000,0.0,0.000,0.000]");
  f.y(kNaN);
  EXPECT_FALSE(web::append_point(out, f));
  EXPECT_EQ(out, "[3,1.500,0.000,0.000,0.0,0.000,0.000]");
  f.y(1e300);
  EXPECT_TRUE(web::append_point(out, f));
  // Printed whole: seven numbers, the third 1e300 again.
  const std::string point = out.substr(out.find("],[") + 2);
  ASSERT_EQ(point.back(), ']');
  EXPECT_EQ(std::count(point.begin(), point.end(), ','), 6) << point;
  const std::size_t y_at = point.find(',', point.find(',') + 1) + 1;
  EXPECT_DOUBLE_EQ(std::strtod(point.c_str() + y_at, nullptr), 1e300) << point;
}

TEST(WireChecks, TheBrowserConsolesCommandsAreCheckedAsANodeChecksThem) {
  const web::LastHeight nan_height = [](const std::string&) -> std::optional<double> { return kNaN; };
  const auto refused = [&](const std::string& body) {
    try {
      web::console_command(body, nan_height);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refused(R"({"walker":"red","context":"in\u0007door"})"), "");
  EXPECT_EQ(refused(R"({"walker":"red","mark":[1e300,0]})"), "a mark farther than 1e7 m from the start");
  // A height off the wire that is NaN counts as unknown.
  const Command mark = web::console_command(R"({"walker":"red","mark":[4,5]})", nan_height);
  EXPECT_EQ(mark.z(), 0.0);
  // 1e308 degrees times pi overflowed to an infinite heading.
  const Command heading = web::console_command(R"({"walker":"red","heading_deg":1e308})", nan_height);
  EXPECT_TRUE(std::isfinite(heading.heading_rad()));
  EXPECT_EQ(command_problem(heading), "");
}

}  // namespace
}  // namespace pdrnav::live
