#pragma once
// GeoJSON (RFC 7946: WGS84, positions [lon, lat, alt]): one FeatureCollection with, per track,
// a LineString feature (name, kind "track", footfalls, start/end times, simplestyle "stroke"
// colour; a MultiLineString cut at +-180 deg if the track crosses the antimeridian) and a Point feature per footfall (name, kind "footfall", index, t, time,
// heading_deg, source, context, "marker-color"). One feature a line, so files diff well.
#include <string>
#include <vector>

#include "pdrnav/export/geodetic_track.hpp"

namespace pdrnav {

class GeoJsonTrackExporter {
 public:
  std::string document(const std::vector<GeodeticTrack>& tracks) const;
};

}  // namespace pdrnav
