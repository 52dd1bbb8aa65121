#include "pdrnav/export/track_export_job.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "pdrnav/common/error.hpp"
#include "pdrnav/eval/track_file.hpp"
#include "pdrnav/export/geodetic_track.hpp"
#include "pdrnav/export/geojson_track_exporter.hpp"
#include "pdrnav/export/gpx_track_exporter.hpp"
#include "pdrnav/export/kml_track_exporter.hpp"
#include "pdrnav/export/utc_time.hpp"
#include "pdrnav/io/atomic_file_writer.hpp"
#include "pdrnav/io/output_guard.hpp"

namespace pdrnav {

namespace {

double horizontal_length(const std::vector<eval::TrackRow>& rows) {
  double d = 0.0;
  for (std::size_t i = 1; i < rows.size(); ++i) d += std::hypot(rows[i].x - rows[i - 1].x, rows[i].y - rows[i - 1].y);
  return d;
}

}  // namespace

TrackExportSummary export_tracks(const TrackExportRequest& request) {
  if (request.tracks.empty()) throw std::invalid_argument("no track to export");
  if (request.kml.empty() && request.geojson.empty() && request.gpx.empty())
    throw std::invalid_argument("no output: give --kml, --geojson and/or --gpx");
  // A map file is made whole and renamed into place; stdout cannot be, and a file named "-"
  // is surely not what was meant.
  for (const auto& [option, path] : {std::pair{"--kml", &request.kml}, {"--geojson", &request.geojson}, {"--gpx", &request.gpx}})
    if (*path == "-") throw std::invalid_argument(std::string(option) + " -: stdout is not supported, give a file name");
  OutputGuard guard;
  for (const TrackExportInput& in : request.tracks) guard.input("the track", in.path);
  guard.output("--kml", request.kml).output("--geojson", request.geojson).output("--gpx", request.gpx).check();

  std::optional<geo::LocalGeodeticFrame> origin;
  if (request.origin) origin.emplace(*request.origin);
  TrackExportSummary summary;
  std::vector<GeodeticTrack> tracks;
  for (const TrackExportInput& in : request.tracks) {
    const std::vector<eval::TrackRow> rows = eval::read_track_csv(in.path);
    GeodeticTrack track;
    track.name = in.name;
    track.color = in.color;
    track.epoch_utc_s = in.epoch_utc_s;
    track.footfalls = geodetic_footfalls(rows, in.path, origin, track.placed_by_origin);
    if (!track.placed_by_origin && origin)
      summary.warnings.push_back(in.path + ": has lat_deg,lon_deg,alt_m columns (its run's origin): --origin not used for it");
    ExportedTrack e;
    e.path = in.path;
    e.name = in.name;
    e.color = in.color.rgb_hex();
    e.footfalls = track.footfalls.size();
    e.distance_m = horizontal_length(rows);
    e.placed_by_origin = track.placed_by_origin;
    try {
      e.start_utc = format_utc_time(track.utc(track.footfalls.front()));
      e.end_utc = format_utc_time(track.utc(track.footfalls.back()));
    } catch (const std::out_of_range& err) {
      throw InputError(in.path, 0, std::string("its times with the start time given: ") + err.what());
    }
    summary.tracks.push_back(std::move(e));
    tracks.push_back(std::move(track));
  }
  // Every document is made before the first is written: a failure leaves no output changed.
  std::vector<std::pair<std::string, std::string>> outputs;
  if (!request.kml.empty()) outputs.emplace_back(request.kml, KmlTrackExporter().document(tracks));
  if (!request.geojson.empty()) outputs.emplace_back(request.geojson, GeoJsonTrackExporter().document(tracks));
  if (!request.gpx.empty()) outputs.emplace_back(request.gpx, GpxTrackExporter().document(tracks));
  for (const auto& [path, content] : outputs) write_file_atomically(path, content);
  return summary;
}

}  // namespace pdrnav
