// pdrnav export: tracks on a map. Track CSVs (from `pdrnav run`) to KML (Google Earth, timed
// gx:Track), GeoJSON (footfalls with their properties) and GPX (track points with times).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "pdrnav/common/json_provenance.hpp"
#include "pdrnav/common/json_writer.hpp"
#include "pdrnav/export/track_export_job.hpp"
#include "pdrnav/export/utc_time.hpp"

namespace pdrnav::cli {

namespace {

struct ExportOptions {
  std::vector<std::string> tracks, names, colors, start_utc;
  std::string origin, kml, geojson, gpx;
  bool json = false;
};

// A bad option value: a usage error (main() prints one line and exits 2).
[[noreturn]] void usage_error(const std::string& option, const std::string& what) {
  throw CLI::ValidationError(option, what);
}

// One value per track, or (for a shared setting) one for all; none is the default.
void check_count(const std::vector<std::string>& values, std::size_t tracks, const char* option, bool one_for_all) {
  if (values.empty() || values.size() == tracks || (one_for_all && values.size() == 1)) return;
  usage_error(option, std::to_string(values.size()) + " given for " + std::to_string(tracks) +
                          " tracks: give one per track" + (one_for_all ? " or one for all" : ""));
}

TrackExportRequest make_request(const ExportOptions& o, std::vector<std::string>& warnings) {
  const std::size_t n = o.tracks.size();
  check_count(o.names, n, "--name", false);
  check_count(o.colors, n, "--color", false);
  check_count(o.start_utc, n, "--start-utc", true);
  TrackExportRequest req;
  req.kml = o.kml;
  req.geojson = o.geojson;
  req.gpx = o.gpx;
  if (!o.origin.empty()) {
    try {
      req.origin = geo::parse_geodetic_point(o.origin);
    } catch (const std::invalid_argument& e) {
      usage_error("--origin", e.what());
    }
  }
  if (o.start_utc.empty())
    warnings.push_back("no --start-utc: times are 1970-01-01T00:00:00Z + the track's t (right for a log stamped in "
                       "Unix time); give --start-utc for the real clock");
  for (std::size_t i = 0; i < n; ++i) {
    TrackExportInput in;
    in.path = o.tracks[i];
    in.name = o.names.empty() ? std::filesystem::path(in.path).stem().string() : o.names[i];
    try {
      in.color = o.colors.empty() ? TrackColor::palette(i) : TrackColor::parse(o.colors[i]);
    } catch (const std::invalid_argument& e) {
      usage_error("--color", e.what());
    }
    if (!o.start_utc.empty()) {
      try {
        in.epoch_utc_s = parse_utc_time(o.start_utc[o.start_utc.size() == 1 ? 0 : i]);
      } catch (const std::invalid_argument& e) {
        usage_error("--start-utc", e.what());
      }
    }
    req.tracks.push_back(std::move(in));
  }
  return req;
}

void print_json(const TrackExportRequest& req, const TrackExportSummary& s, const std::vector<std::string>& warnings) {
  JsonWriter w;
  w.begin_object();
  write_json_provenance(w);
  w.field("command", "export").key("tracks").begin_array();
  for (const ExportedTrack& t : s.tracks)
    w.begin_object()
        .field("input", t.path)
        .field("name", t.name)
        .field("color", t.color)
        .field("footfalls", t.footfalls)
        .field("distance_m", t.distance_m)
        .field("placed_by", t.placed_by_origin ? "origin" : "columns")
        .field("start_utc", t.start_utc)
        .field("end_utc", t.end_utc)
        .end_object();
  w.end_array().field("kml", req.kml).field("geojson", req.geojson).field("gpx", req.gpx);
  w.key("warnings").begin_array();
  for (const auto& line : warnings) w.value(line);
  w.end_array().end_object();
  std::printf("%s\n", w.str().c_str());
}

void print_summary(const TrackExportRequest& req, const TrackExportSummary& s) {
  for (const ExportedTrack& t : s.tracks)
    std::printf("track      %s: \"%s\" %s, %zu footfalls, %.1f m, %s to %s%s\n", t.path.c_str(), t.name.c_str(),
                t.color.c_str(), t.footfalls, t.distance_m, t.start_utc.c_str(), t.end_utc.c_str(),
                t.placed_by_origin ? " (placed at --origin)" : "");
  for (const auto& [label, path] : {std::pair{"kml", req.kml}, {"geojson", req.geojson}, {"gpx", req.gpx}})
    if (!path.empty()) std::printf("%-10s %s\n", label, path.c_str());
}

}  // namespace

void add_export_command(CLI::App& app) {
  auto opt = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Put tracks on a map: KML (Google Earth, timed gx:Track), GeoJSON (line + footfall points) and/or GPX, every "
      "track in each file. Without --start-utc, times are 1970-01-01T00:00:00Z + the track's t (a warning says so)");
  cmd->add_option("tracks", opt->tracks, "Track CSVs from `pdrnav run` (one per walker or run)")->required();
  cmd->add_option("--kml", opt->kml, "KML 2.2 file to write (overwritten whole, never left half-written)");
  cmd->add_option("--geojson", opt->geojson, "GeoJSON (RFC 7946) file to write");
  cmd->add_option("--gpx", opt->gpx, "GPX 1.1 file to write");
  cmd->add_option("--name", opt->names, "Name of each track on the map, once per track in order (default: file stem)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--color", opt->colors,
                  "Line colour of each track, once per track: #rrggbb or " + TrackColor::names() +
                      " (default: a fixed palette)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--start-utc", opt->start_utc,
                  "UTC of the track's t = 0, ISO 8601 (e.g. 2026-12-15T09:30:00Z or +01:00); once for all tracks or "
                  "once per track. Default 1970-01-01T00:00:00Z, so times are the track's own t")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--origin", opt->origin,
                  "Start point LAT,LON[,ALT_M] (deg, deg, m above the ellipsoid) for tracks without lat_deg,lon_deg,alt_m "
                  "columns (a run without an origin); a track with them keeps its own");
  cmd->add_flag("--json", opt->json, "Print the summary as one JSON object");
  cmd->callback([opt]() {
    if (opt->kml.empty() && opt->geojson.empty() && opt->gpx.empty())
      usage_error("export", "give at least one of --kml, --geojson, --gpx");
    std::vector<std::string> warnings;
    const TrackExportRequest req = make_request(*opt, warnings);
    const TrackExportSummary s = export_tracks(req);
    warnings.insert(warnings.end(), s.warnings.begin(), s.warnings.end());
    for (const auto& line : warnings) std::fprintf(stderr, "pdrnav: warning: %s\n", line.c_str());
    if (opt->json) {
      print_json(req, s, warnings);
    } else {
      print_summary(req, s);
    }
  });
}

}  // namespace pdrnav::cli
