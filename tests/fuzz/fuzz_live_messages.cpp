// The live topics' samples as a participant receives them off the network (docs/live.md):
// the first byte picks the topic's type (ImuBatch, Footfall, WalkerStatus, Command), the rest
// is the serialized payload (CDR encapsulation first) that a DataReader hands to the type
// support the participant registered (live::*WireType) and deserializes into the sample its
// listener reuses (so it starts as the previous sample here). Then what the reader does with it:
// - ImuBatch (the node): walker_name_problem, check_batch. Oracles: an accepted name is 1 to 64
//   bytes without control bytes; the checked samples are finite, in the batch's order, and
//   with the dropped ones as many as the batch's.
// - Command (the node): command_problem. Oracle: an accepted one has a known kind, a context
//   without control bytes or finite numbers for it, and a walker "*" or a name
//   walker_name_problem accepts.
// - Footfall (the consoles): merge_footfall into a track; append_point (the page's POINT).
//   Oracles: the track stays by step, each step once, this one at its step; a POINT is seven
//   JSON numbers that say what the footfall says.
// - WalkerStatus (the consoles): what both show of a walker (news_age_s, current_context, ...).
// Every type: no crash or exception (deserialize must never throw: Fast DDS calls it on its
// threads); a refused payload leaves a default sample, whose empty name every reader refuses;
// an accepted one serializes again and deserializes to the same sample (compared as their
// serializations: operator== says NaN != NaN).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "pdrnav/live/live_messages.hpp"
#include "pdrnav/live/team_tracks.hpp"
#include "pdrnav/live/team_watcher.hpp"
#include "pdrnav/live/wire_types.hpp"
#include "pdrnav/web/team_feed.hpp"

namespace {

using namespace pdrnav_fuzz;
namespace live = pdrnav::live;
using eprosima::fastrtps::rtps::SerializedPayload_t;

template <class Type>
std::vector<char> serialized(Type& type, typename Type::Sample& sample) {
  SerializedPayload_t p(type.getSerializedSizeProvider(&sample)());
  require(type.serialize(&sample, &p), "a sample that deserialized does not serialize");
  return {reinterpret_cast<char*>(p.data), reinterpret_cast<char*>(p.data) + p.length};
}

// What the DataReader does with a received payload.
template <class Type>
bool deserialize(Type& type, const void* data, std::size_t size, typename Type::Sample& sample) {
  SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  bool ok = false;
  expect_documented([&] { ok = type.deserialize(&payload, &sample); });
  return ok;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool no_control_byte(const std::string& text) {
  for (const char c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return false;
  return true;
}

void check_name(const std::string& name) {
  if (!live::walker_name_problem(name).empty()) return;
  require(!name.empty() && name.size() <= live::kMaxWalkerName, "accepted a walker name of " + std::to_string(name.size()) + " bytes");
  require(no_control_byte(name), "accepted a walker name with a control byte");
}

void check(const live::ImuBatch& b) {
  check_name(b.walker().to_string());
  const live::BatchCheck c = live::check_batch(b);
  require(c.samples.size() + c.dropped == b.samples().size(), "checked + dropped samples are not the batch's");
  require(c.dropped == 0 ? c.why.empty() : !c.why.empty(), "dropped samples without a reason, or a reason for none");
  const auto same = [&b](const live::ImuSampleData& d, const pdrnav::ImuSample& s) {
    bool eq = same_bits(d.t(), s.t);
    for (int i = 0; i < 3; ++i) {
      eq = eq && same_bits(d.gyro()[i], s.gyro[i]) && same_bits(d.accel()[i], s.accel[i]);
      if (b.has_mag()) eq = eq && same_bits(d.mag()[i], s.mag[i]);
    }
    return eq;
  };
  std::size_t next = 0;  // the checked samples are a subsequence of the batch's
  for (const pdrnav::ImuSample& s : c.samples) {
    require(std::isfinite(s.t) && s.gyro.allFinite() && s.accel.allFinite(), "a checked sample is not finite");
    require(s.has_mag == b.has_mag() && (!s.has_mag || s.mag.allFinite()), "a checked sample's magnetometer");
    while (next < b.samples().size() && !same(b.samples()[next], s)) ++next;
    require(next < b.samples().size(), "checked samples are not the batch's, in its order");
    ++next;
  }
}

void check(const live::Command& c) {
  if (!live::command_problem(c).empty()) return;
  const std::string walker = c.walker().to_string();
  require(walker == "*" || live::walker_name_problem(walker).empty(), "accepted a command to a walker name refused");
  switch (c.kind()) {
    case live::CommandKind::SET_CONTEXT:
      require(!c.text().to_string().empty() && no_control_byte(c.text().to_string()), "accepted a context that is empty or has a control byte");
      break;
    case live::CommandKind::MARK_POSITION:
      require(std::isfinite(c.x()) && std::isfinite(c.y()) && std::isfinite(c.z()), "accepted a mark that is not finite");
      break;
    case live::CommandKind::SET_HEADING: require(std::isfinite(c.heading_rad()), "accepted a heading that is not finite"); break;
    case live::CommandKind::RESET: break;
    default: finding("accepted an unknown command kind");
  }
}

// A POINT: [step, x, y, z, heading_deg, sigma_horizontal_m, t], each a JSON number.
void check_point(const std::string& point, const live::Footfall& f) {
  require(point.size() > 2 && point.front() == '[' && point.back() == ']', "a POINT is not an array: " + point);
  std::vector<std::string> fields;
  std::size_t from = 1;
  for (std::size_t comma; (comma = point.find(',', from)) != std::string::npos; from = comma + 1)
    fields.push_back(point.substr(from, comma - from));
  fields.push_back(point.substr(from, point.size() - 1 - from));
  require(fields.size() == 7, "a POINT without 7 fields: " + point);
  require(fields[0] == std::to_string(f.step()), "a POINT's step: " + point);
  const double want[] = {f.x(), f.y(), f.z(), live::compass_deg(f.heading_rad()), f.sigma_horizontal_m(), f.t()};
  for (std::size_t i = 1; i < 7; ++i) {
    const std::string& text = fields[i];
    const bool json_number = !text.empty() && text.find_first_not_of("-0123456789.") == std::string::npos;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    require(json_number && end == text.c_str() + text.size() && std::isfinite(v), "a POINT field is not a JSON number: " + point);
    const double step = i == 4 ? 0.05 : 0.0005;  // %.1f for the heading, %.3f for the rest
    require(std::fabs(v - want[i - 1]) <= step * (1 + 1e-9) + 1e-15 * std::fabs(want[i - 1]), "a POINT field is not the footfall's: " + point);
  }
}

void check(const live::Footfall& f) {
  check_name(f.walker().to_string());
  // Into a track with a gap (4), as a console holds it.
  std::vector<live::Footfall> track;
  for (const std::uint64_t step : {1, 2, 3, 5, 8}) {
    live::Footfall g;
    g.walker(f.walker());
    g.step(step);
    track.push_back(g);
  }
  const std::vector<live::Footfall> before = track;
  const bool appended = live::merge_footfall(track, f);
  require(appended == (f.step() > before.back().step()), "merge_footfall: appended, or not, wrongly");
  bool known = false;
  for (const auto& g : before) known = known || g.step() == f.step();
  require(track.size() == before.size() + (known ? 0 : 1), "merge_footfall: a step twice, or one lost");
  std::size_t found = 0;
  for (std::size_t i = 0; i < track.size(); ++i) {
    require(i == 0 || track[i - 1].step() < track[i].step(), "merge_footfall: the track is not by step");
    if (track[i].step() == f.step()) found += same_bits(track[i].x(), f.x()) && track[i].source() == f.source();
  }
  require(found == 1, "merge_footfall: the footfall is not in its place");

  // The page's POINT, alone and after another; none for a footfall that is not all finite.
  std::string point;
  const bool drawn = pdrnav::web::append_point(point, f);
  bool finite = true;
  for (const double v : {f.x(), f.y(), f.z(), f.heading_rad(), f.sigma_horizontal_m(), f.t()}) finite = finite && std::isfinite(v);
  require(drawn == finite && drawn == !point.empty(), "append_point: a POINT for a value that is not finite, or none for a footfall");
  if (drawn) {
    check_point(point, f);
    std::string two = "[0,0.000,0.000,0.000,0.0,0.000,0.000]";
    pdrnav::web::append_point(two, f);
    require(two == "[0,0.000,0.000,0.000,0.0,0.000,0.000]," + point, "append_point after a point");
  }

  live::WalkerView v;
  v.last_footfall = f;
  require(live::current_context(v) == f.env_context().to_string(), "a footfall's context is not the walker's");
}

void check(const live::WalkerStatus& s) {
  check_name(s.walker().to_string());
  live::WalkerView v;
  v.name = s.walker().to_string();
  v.status = s;
  v.since_status_s = 0.25;
  const double age = live::news_age_s(v);
  require(age >= 0.0, "a status gives a news age that is not >= 0");
  require(live::current_context(v) == s.env_context().to_string(), "a status's context is not the walker's");
  require(live::context_is_automatic(v) == (!s.env_context().to_string().empty() && s.context_automatic()),
          "a status's context_automatic");
  require(same_bits(live::distance_m(v), s.distance_m()), "a status's distance is not the walker's");
}

// A sample as a listener holds it from the one before (TakingListener reuses its sample).
void previous(live::ImuBatch& b) {
  b = live::make_batch("previous", 7, std::vector<pdrnav::ImuSample>(3));
  b.end_of_stream(true);
}
void previous(live::Footfall& f) {
  f.walker("previous");
  f.step(7);
  f.x(1.5);
  f.source("magnetometer");
}
void previous(live::WalkerStatus& s) {
  s.walker("previous");
  s.aligned(true);
  s.aid_status("calibrated");
}
void previous(live::Command& c) {
  c.walker("previous");
  c.kind(live::CommandKind::MARK_POSITION);
  c.x(2.5);
}

template <class Type>
void decode(const std::uint8_t* data, std::size_t size) {
  static Type type;  // one per participant, as registered
  using Sample = typename Type::Sample;
  Sample sample;
  previous(sample);
  if (!deserialize(type, data, size, sample)) {
    Sample none;
    require(serialized(type, sample) == serialized(type, none), "a refused payload left a sample that is not the default");
    require(!live::walker_name_problem(sample.walker().to_string()).empty(), "a refused payload left a walker name");
    return;
  }
  const std::vector<char> bytes = serialized(type, sample);
  Sample again;
  require(deserialize(type, bytes.data(), bytes.size(), again), "a sample serialized again does not deserialize");
  require(serialized(type, again) == bytes, "a sample serialized again deserializes to another sample");
  check(sample);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t* payload = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] % 4) {
    case 0: decode<live::ImuBatchWireType>(payload, n); break;
    case 1: decode<live::FootfallWireType>(payload, n); break;
    case 2: decode<live::WalkerStatusWireType>(payload, n); break;
    case 3: decode<live::CommandWireType>(payload, n); break;
  }
  return 0;
}
