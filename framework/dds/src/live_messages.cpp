#include "pdrnav/live/live_messages.hpp"

#include <algorithm>
#include <cmath>

#include "pdrnav/common/printable.hpp"

namespace pdrnav::live {

namespace {
bool finite3(const std::array<double, 3>& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }
Eigen::Vector3d vec(const std::array<double, 3>& v) { return {v[0], v[1], v[2]}; }
}  // namespace

BatchCheck check_batch(const ImuBatch& batch) {
  BatchCheck c;
  c.samples.reserve(std::min<std::size_t>(batch.samples().size(), kMaxBatch));
  std::size_t i = 0;
  for (const ImuSampleData& d : batch.samples()) {
    const char* why = nullptr;
    // The IDL's bound, which the generated decoding does not enforce: a writer that ignores
    // it gets the rest dropped, not a node that takes any amount of memory per sample.
    if (i++ >= kMaxBatch) {
      why = "more than 256 samples in a batch";
    } else if (!std::isfinite(d.t()) || !finite3(d.gyro()) || !finite3(d.accel()) ||
               (batch.has_mag() && !finite3(d.mag()))) {
      why = "a non-finite value";
    }
    if (why) {
      if (c.dropped++ == 0) c.why = why;
      continue;
    }
    ImuSample s;
    s.t = d.t();
    s.gyro = vec(d.gyro());
    s.accel = vec(d.accel());
    s.has_mag = batch.has_mag();
    if (s.has_mag) s.mag = vec(d.mag());
    c.samples.push_back(s);
  }
  return c;
}

std::string text_problem(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_sequence_length(text.substr(i));
    if (n == 0) return "not UTF-8";
    const auto c = static_cast<unsigned char>(text[i]);
    // C0, DEL and C1 (U+0080-U+009F, which some terminals obey as escapes).
    if ((n == 1 && (c < 0x20 || c == 0x7f)) || (n == 2 && c == 0xc2 && static_cast<unsigned char>(text[i + 1]) < 0xa0))
      return "a control character";
    i += n;
  }
  return "";
}

std::string walker_name_problem(const std::string& name) {
  if (name.empty()) return "an empty walker name";
  if (name == "*") return "'*' is reserved (a command to every walker)";
  if (name.size() > kMaxWalkerName) return "a walker name longer than 64 characters";
  if (const std::string problem = text_problem(name); !problem.empty()) return "a walker name with " + problem;
  return "";
}

std::string command_problem(const Command& c) {
  const std::string walker = c.walker().to_string();
  if (walker != "*")
    if (std::string problem = walker_name_problem(walker); !problem.empty()) return problem;
  switch (c.kind()) {
    case CommandKind::SET_CONTEXT: {
      const std::string text = c.text().to_string();
      if (text.empty()) return "a context command without a context";
      const std::string problem = text_problem(text);
      return problem.empty() ? "" : "a context with " + problem;
    }
    case CommandKind::MARK_POSITION:
      if (!std::isfinite(c.x()) || !std::isfinite(c.y()) || !std::isfinite(c.z())) return "a mark that is not finite";
      // A track is metres to kilometres from its start; 1e300 would stay in it for good.
      return std::abs(c.x()) <= kMaxMarkM && std::abs(c.y()) <= kMaxMarkM && std::abs(c.z()) <= kMaxMarkM
                 ? ""
                 : "a mark farther than 1e7 m from the start";
    case CommandKind::SET_HEADING:
      return std::isfinite(c.heading_rad()) ? "" : "a heading that is not finite";
    case CommandKind::RESET:
      return "";
  }
  return "an unknown command kind " + std::to_string(static_cast<std::uint32_t>(c.kind()));
}

Footfall footfall_message(const std::string& walker, const TrackPoint& p, const FootfallContext& c,
                          const std::optional<geo::LocalGeodeticFrame>& frame) {
  Footfall m;
  m.walker(walker);
  m.step(c.step);
  m.sample_index(p.index);
  m.t(p.t);
  m.x(p.position.x());
  m.y(p.position.y());
  m.z(p.position.z());
  m.heading_rad(p.heading_rad);
  m.sigma_horizontal_m(p.sigma_horizontal_m);
  m.sigma_heading_rad(p.sigma_heading_rad);
  m.step_length_m(p.step_length_m);
  m.distance_m(c.distance_m);
  m.source(p.source);
  m.env_context(p.context);
  m.context_automatic(c.context_automatic);
  if (frame) {
    const geo::GeodeticPoint g = frame->to_geodetic(p.position);
    m.has_geodetic(true);
    m.lat_deg(g.lat_deg);
    m.lon_deg(g.lon_deg);
    m.alt_m(g.alt_m);
  }
  return m;
}

ImuBatch make_batch(const std::string& walker, std::uint64_t seq, const std::vector<ImuSample>& samples) {
  ImuBatch b;
  b.walker(walker);
  b.batch_seq(seq);
  bool mag = !samples.empty();
  for (const auto& s : samples) mag = mag && s.has_mag;
  b.has_mag(mag);
  b.samples().reserve(samples.size());
  for (const auto& s : samples) {
    ImuSampleData d;
    d.t(s.t);
    d.gyro({s.gyro.x(), s.gyro.y(), s.gyro.z()});
    d.accel({s.accel.x(), s.accel.y(), s.accel.z()});
    if (mag) d.mag({s.mag.x(), s.mag.y(), s.mag.z()});
    b.samples().push_back(d);
  }
  return b;
}

}  // namespace pdrnav::live
