#include "pdrnav/live/live_messages.hpp"

#include <cmath>

namespace pdrnav::live {

namespace {
bool finite3(const std::array<double, 3>& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }
Eigen::Vector3d vec(const std::array<double, 3>& v) { return {v[0], v[1], v[2]}; }
}  // namespace

BatchCheck check_batch(const ImuBatch& batch) {
  BatchCheck c;
  c.samples.reserve(batch.samples().size());
  for (const ImuSampleData& d : batch.samples()) {
    const char* why = nullptr;
    if (!std::isfinite(d.t()) || !finite3(d.gyro()) || !finite3(d.accel()) || (batch.has_mag() && !finite3(d.mag()))) {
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

std::string walker_name_problem(const std::string& name) {
  if (name.empty()) return "an empty walker name";
  if (name == "*") return "'*' is reserved (a command to every walker)";
  if (name.size() > kMaxWalkerName) return "a walker name longer than 64 characters";
  return "";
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
