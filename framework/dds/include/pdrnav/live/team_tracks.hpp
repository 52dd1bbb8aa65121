#pragma once
// A team's tracks on the Earth, for the map exports (KML, GeoJSON, GPX) of both consoles.
#include <optional>
#include <string>
#include <vector>

#include "pdrnav/export/geodetic_track.hpp"
#include "pdrnav/geo/local_geodetic_frame.hpp"
#include "pdrnav/live/team_watcher.hpp"

namespace pdrnav::live {

// Compass degrees in [0, 360) of a heading in radians (clockwise from north).
double compass_deg(double heading_rad);

// Every walker with footfalls (view.footfalls: the whole track). A footfall keeps its own
// lat/lon (its node's origin); one without is placed by `origin`. A walker that cannot be
// placed (no lat/lon and no origin) is left out and its name added to `unplaced`.
std::vector<GeodeticTrack> geodetic_tracks(const std::vector<WalkerView>& walkers,
                                           const std::optional<geo::LocalGeodeticFrame>& origin,
                                           std::vector<std::string>& unplaced);

}  // namespace pdrnav::live
