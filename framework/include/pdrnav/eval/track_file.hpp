#pragma once
// Reader for the track file that `pdrnav run` writes: CSV with a header, one row per footfall
// (end of stance). Columns are found by name; t,x,y,z,heading_deg are required; source,
// context and the geodetic lat_deg,lon_deg,alt_m (all three or none) are read if present and
// any other columns are ignored. Positions are ENU metres from the start point, heading in compass
// degrees (clockwise from north).
#include <string>
#include <vector>

namespace pdrnav::eval {

// One row as read back (not pdrnav::TrackPoint, the richer in-memory type the run writes from).
struct TrackRow {
  double t = 0.0;  // s
  double x = 0.0;  // east, m
  double y = 0.0;  // north, m
  double z = 0.0;  // up, m
  double heading_deg = 0.0;
  // The context the heading host was in; "" without a context column or a host.
  std::string context = {};
  // What decided the heading (`pdr` without aiding); "" without a source column.
  std::string source = {};
  // WGS84 position (a run with an origin writes it); only meaningful when geodetic is true.
  bool geodetic = false;
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double alt_m = 0.0;  // above the ellipsoid
};

// Strict: a missing column, a non-numeric, empty, NaN or infinite cell, a row with the wrong
// number of fields, a time that does not increase, only some of lat_deg,lon_deg,alt_m or a
// latitude/longitude out of range throws InputError "FILE:LINE: what".
// Blank lines are skipped. A file with a header and no rows gives an empty track.
std::vector<TrackRow> read_track_csv(const std::string& path);

}  // namespace pdrnav::eval
