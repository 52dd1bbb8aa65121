#pragma once
// `pdrnav export`'s wiring: read track CSVs, place them on WGS84, write KML, GeoJSON and/or
// GPX with every track in each file. Nothing is written before every track has been read and
// every check passed; each output is written whole or not at all (write_file_atomically), and
// an output that is the same file as an input or another output is refused (OutputGuard).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "pdrnav/export/track_color.hpp"
#include "pdrnav/geo/local_geodetic_frame.hpp"

namespace pdrnav {

struct TrackExportInput {
  std::string path;          // track CSV (`pdrnav run --output`)
  std::string name;          // shown on the map
  TrackColor color;
  double epoch_utc_s = 0.0;  // UTC (POSIX s) of the track's t = 0
};

struct TrackExportRequest {
  std::vector<TrackExportInput> tracks;
  // For tracks without lat_deg,lon_deg,alt_m columns: where their x,y,z = 0 is.
  std::optional<geo::GeodeticPoint> origin;
  std::string kml, geojson, gpx;  // files to write, "" = not that format
};

struct ExportedTrack {
  std::string path, name, color;  // color "#rrggbb"
  std::size_t footfalls = 0;
  double distance_m = 0.0;        // horizontal path length (x,y)
  bool placed_by_origin = false;  // its x,y,z placed at the request's origin
  std::string start_utc, end_utc; // first and last footfall
};

struct TrackExportSummary {
  std::vector<ExportedTrack> tracks;
  std::vector<std::string> warnings;  // one line each
};

// Throws InputError (a track, an output) or std::invalid_argument (no track, no output).
TrackExportSummary export_tracks(const TrackExportRequest& request);

}  // namespace pdrnav
