#pragma once
// A track ready for a map: its footfalls on WGS84 with UTC times, and how it is shown (name,
// colour). Made from a track CSV (eval::read_track_csv) by its own lat_deg,lon_deg,alt_m
// columns or, without them, by placing its ENU x,y,z at a given start point.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "pdrnav/eval/track_file.hpp"
#include "pdrnav/export/track_color.hpp"
#include "pdrnav/geo/local_geodetic_frame.hpp"

namespace pdrnav {

struct GeodeticFootfall {
  std::size_t index = 0;    // 0-based row of the track
  double t = 0.0;           // track time, s
  geo::GeodeticPoint position;
  double heading_deg = 0.0; // compass, clockwise from north
  std::string source, context;
};

struct GeodeticTrack {
  std::string name;
  TrackColor color;
  double epoch_utc_s = 0.0;  // UTC (POSIX s) of track time 0
  std::vector<GeodeticFootfall> footfalls;
  bool placed_by_origin = false;  // x,y,z converted at a given origin (no geodetic columns)

  double utc(const GeodeticFootfall& f) const { return epoch_utc_s + f.t; }
};

// The footfalls of `rows` (read from `path`): the rows' own geodetic columns if they have
// them (`origin` is then not used), else x,y,z placed at `origin`. Throws InputError naming
// `path` if there is neither, or if the track has fewer than 2 footfalls (nothing to draw).
// placed_by_origin: set to whether `origin` was used.
std::vector<GeodeticFootfall> geodetic_footfalls(const std::vector<eval::TrackRow>& rows, const std::string& path,
                                                 const std::optional<geo::LocalGeodeticFrame>& origin,
                                                 bool& placed_by_origin);

}  // namespace pdrnav
