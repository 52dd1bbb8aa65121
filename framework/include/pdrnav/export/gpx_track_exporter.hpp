#pragma once
// GPX 1.1: one <trk> per track (its name), one <trkseg>, a <trkpt lat lon> per footfall with
// <ele> (the track's height, m) and <time> (UTC). GPX has no standard line colour.
#include <string>
#include <vector>

#include "pdrnav/export/geodetic_track.hpp"

namespace pdrnav {

class GpxTrackExporter {
 public:
  std::string document(const std::vector<GeodeticTrack>& tracks, const std::string& title = "pdrnav tracks") const;
};

}  // namespace pdrnav
