#include "pdrnav/live/team_tracks.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pdrnav::live {

double compass_deg(double heading_rad) {
  // Within a turn first (exact, and a no-op on a real heading): heading_rad * 180 overflows
  // to inf beyond 1e306, and a footfall off the wire may say anything.
  const double d = std::fmod(std::fmod(heading_rad, 2.0 * std::numbers::pi) * 180.0 / std::numbers::pi, 360.0);
  const double c = d < 0.0 ? d + 360.0 : d;
  return c >= 360.0 ? 0.0 : c;  // -1e-20 + 360 rounds to 360
}

std::vector<GeodeticTrack> geodetic_tracks(const std::vector<WalkerView>& walkers,
                                           const std::optional<geo::LocalGeodeticFrame>& origin,
                                           std::vector<std::string>& unplaced) {
  std::vector<GeodeticTrack> tracks;
  for (const auto& v : walkers) {
    if (v.footfalls.empty()) continue;  // nothing to draw yet
    const bool placeable = origin || std::all_of(v.footfalls.begin(), v.footfalls.end(),
                                                 [](const Footfall& f) { return f.has_geodetic(); });
    if (!placeable) {
      unplaced.push_back(v.name);
      continue;
    }
    GeodeticTrack t;
    t.name = v.name;
    t.color = v.color;
    for (std::size_t i = 0; i < v.footfalls.size(); ++i) {
      const Footfall& f = v.footfalls[i];
      GeodeticFootfall g;
      g.index = i;
      g.t = f.t();
      if (f.has_geodetic()) {
        g.position = {f.lat_deg(), f.lon_deg(), f.alt_m()};
      } else {
        g.position = origin->to_geodetic({f.x(), f.y(), f.z()});
        t.placed_by_origin = true;
      }
      g.heading_deg = compass_deg(f.heading_rad());
      g.source = f.source().to_string();
      g.context = f.env_context().to_string();
      t.footfalls.push_back(std::move(g));
    }
    tracks.push_back(std::move(t));
  }
  return tracks;
}

}  // namespace pdrnav::live
