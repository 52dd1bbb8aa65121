#pragma once
// KML 2.2 for Google Earth (the paper's Fig. 6 is such an overlay): per track a Style (line and
// icon in its colour, KML's aabbggrr), a Placemark with a timed gx:Track (<when> and
// <gx:coord> per footfall, so the time slider replays the walk) and start and end Placemarks.
// The track is clamped to the ground: its heights are above the ellipsoid at the origin's
// altitude, KML's "absolute" means above sea level, and a foot sensor's height is not the
// point of a map; the heights stay in <gx:coord> for tools that read them.
#include <string>
#include <vector>

#include "pdrnav/export/geodetic_track.hpp"

namespace pdrnav {

class KmlTrackExporter {
 public:
  // The whole document (UTF-8); `title` names the KML Document.
  std::string document(const std::vector<GeodeticTrack>& tracks, const std::string& title = "pdrnav tracks") const;
};

}  // namespace pdrnav
