#include "pdrnav/export/geojson_track_exporter.hpp"

#include <cmath>
#include <vector>

#include "map_text.hpp"
#include "pdrnav/common/json_provenance.hpp"
#include "pdrnav/common/json_writer.hpp"
#include "pdrnav/export/utc_time.hpp"
#include "pdrnav/version.hpp"

namespace pdrnav {

namespace {

using detail::map_text;

void position(JsonWriter& w, const geo::GeodeticPoint& p) {
  w.begin_array().fixed(p.lon_deg, 9).fixed(p.lat_deg, 9).fixed(p.alt_m, 4).end_array();
}

// The track cut where it crosses the antimeridian, as RFC 7946 (3.1.9) asks: one part per side,
// each ending on +-180 deg at the latitude interpolated there, so that a map does not draw a
// line around the world. A footfall is metres from the last, so a jump of over 180 deg in
// longitude is a crossing.
std::vector<std::vector<geo::GeodeticPoint>> antimeridian_parts(const std::vector<GeodeticFootfall>& footfalls) {
  std::vector<std::vector<geo::GeodeticPoint>> parts(1);
  for (const GeodeticFootfall& f : footfalls) {
    const geo::GeodeticPoint& b = f.position;
    if (!parts.back().empty()) {
      const geo::GeodeticPoint a = parts.back().back();
      const double dlon = b.lon_deg - a.lon_deg;
      if (std::abs(dlon) > 180.0) {
        const double edge = dlon > 0 ? -180.0 : 180.0;            // the side a is on
        const double unwrapped = b.lon_deg + (dlon > 0 ? -360.0 : 360.0);
        const double k = (edge - a.lon_deg) / (unwrapped - a.lon_deg);
        const geo::GeodeticPoint at{a.lat_deg + k * (b.lat_deg - a.lat_deg), edge, a.alt_m + k * (b.alt_m - a.alt_m)};
        parts.back().push_back(at);
        parts.push_back({{at.lat_deg, -edge, at.alt_m}});
      }
    }
    parts.back().push_back(b);
  }
  return parts;
}

std::string line_feature(const GeodeticTrack& track) {
  JsonWriter w;
  w.begin_object().field("type", "Feature");
  w.key("properties")
      .begin_object()
      .field("name", map_text(track.name))
      .field("kind", "track")
      .field("footfalls", track.footfalls.size())
      .field("start_time", format_utc_time(track.utc(track.footfalls.front())))
      .field("end_time", format_utc_time(track.utc(track.footfalls.back())))
      .field("stroke", track.color.rgb_hex())
      .end_object();
  const auto parts = antimeridian_parts(track.footfalls);
  w.key("geometry").begin_object().field("type", parts.size() == 1 ? "LineString" : "MultiLineString");
  w.key("coordinates").begin_array();
  for (const auto& part : parts) {
    if (parts.size() > 1) w.begin_array();
    for (const geo::GeodeticPoint& p : part) position(w, p);
    if (parts.size() > 1) w.end_array();
  }
  w.end_array().end_object().end_object();
  return w.str();
}

std::string point_feature(const GeodeticTrack& track, const GeodeticFootfall& f) {
  JsonWriter w;
  w.begin_object().field("type", "Feature");
  w.key("properties")
      .begin_object()
      .field("name", map_text(track.name))
      .field("kind", "footfall")
      .field("index", f.index)
      .key("t")
      .fixed(f.t, 4)
      .field("time", format_utc_time(track.utc(f)))
      .key("heading_deg")
      .fixed(f.heading_deg, 3)
      .field("source", map_text(f.source))
      .field("context", map_text(f.context))
      .field("marker-color", track.color.rgb_hex())
      .end_object();
  w.key("geometry").begin_object().field("type", "Point").key("coordinates");
  position(w, f.position);
  w.end_object().end_object();
  return w.str();
}

}  // namespace

std::string GeoJsonTrackExporter::document(const std::vector<GeodeticTrack>& tracks) const {
  // RFC 7946 allows foreign members: what wrote the file, as in every JSON pdrnav writes.
  std::string out = "{\"type\":\"FeatureCollection\",\"format_version\":" + std::to_string(kJsonFormatVersion) +
                    ",\"pdrnav_version\":" + JsonWriter::quote(kVersion) + ",\"features\":[\n";
  bool first = true;
  auto add = [&](const std::string& feature) {
    out += first ? "" : ",\n";
    out += feature;
    first = false;
  };
  for (const GeodeticTrack& track : tracks) {
    add(line_feature(track));
    for (const GeodeticFootfall& f : track.footfalls) add(point_feature(track, f));
  }
  out += "\n]}\n";
  return out;
}

}  // namespace pdrnav
