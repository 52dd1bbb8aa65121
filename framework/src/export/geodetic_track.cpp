#include "pdrnav/export/geodetic_track.hpp"

#include <Eigen/Core>

#include "pdrnav/common/error.hpp"

namespace pdrnav {

std::vector<GeodeticFootfall> geodetic_footfalls(const std::vector<eval::TrackRow>& rows, const std::string& path,
                                                 const std::optional<geo::LocalGeodeticFrame>& origin,
                                                 bool& placed_by_origin) {
  if (rows.size() < 2)
    throw InputError(path, 0, std::to_string(rows.size()) + " footfalls: a track needs at least 2 to be drawn on a map");
  // read_track_csv gives every row the geodetic columns or none.
  placed_by_origin = !rows.front().geodetic;
  if (placed_by_origin && !origin)
    throw InputError(path, 0,
                     "no lat_deg,lon_deg,alt_m columns (the run had no origin): give --origin LAT,LON[,ALT_M], the "
                     "start point, to place the track's x,y,z");
  std::vector<GeodeticFootfall> out;
  out.reserve(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const eval::TrackRow& r = rows[i];
    GeodeticFootfall f;
    f.index = i;
    f.t = r.t;
    f.position = placed_by_origin ? origin->to_geodetic(Eigen::Vector3d(r.x, r.y, r.z))
                                  : geo::GeodeticPoint{r.lat_deg, r.lon_deg, r.alt_m};
    f.heading_deg = r.heading_deg;
    f.source = r.source;
    f.context = r.context;
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace pdrnav
