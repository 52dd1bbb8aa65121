#include "pdrnav/export/geojson_track_exporter.hpp"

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
  w.key("geometry").begin_object().field("type", "LineString").key("coordinates").begin_array();
  for (const GeodeticFootfall& f : track.footfalls) position(w, f.position);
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
