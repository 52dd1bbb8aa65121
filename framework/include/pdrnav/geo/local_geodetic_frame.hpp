#pragma once
// The track's world frame tied to the Earth: ENU metres from a start point on WGS84 <->
// latitude, longitude and height above the ellipsoid (GeographicLib::LocalCartesian). A track
// is ENU from its start, so with the start's geodetic position (`--origin`, `origin:`) every
// footfall gets its place on a map.
#include <memory>
#include <string_view>

#include <Eigen/Core>

namespace GeographicLib {
class LocalCartesian;
}

namespace pdrnav::geo {

// WGS84, degrees and metres above the ellipsoid.
struct GeodeticPoint {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double alt_m = 0.0;
};

// "LAT,LON[,ALT_M]", e.g. "46.5197,6.5668,372" (ALT_M defaults to 0). Throws
// std::invalid_argument saying which part is wrong.
GeodeticPoint parse_geodetic_point(std::string_view text);

// lat in [-90, 90], lon in [-180, 180], a finite altitude; throws std::invalid_argument.
void validate_geodetic_point(const GeodeticPoint& p);

class LocalGeodeticFrame {
 public:
  // origin: the geodetic position of ENU (0, 0, 0); validated (std::invalid_argument).
  explicit LocalGeodeticFrame(const GeodeticPoint& origin);

  const GeodeticPoint& origin() const { return origin_; }
  GeodeticPoint to_geodetic(const Eigen::Vector3d& enu_m) const;
  Eigen::Vector3d to_enu(const GeodeticPoint& p) const;

 private:
  GeodeticPoint origin_;
  // Shared and immutable: copies of a frame are cheap and GeographicLib stays out of this header.
  std::shared_ptr<const GeographicLib::LocalCartesian> projection_;
};

}  // namespace pdrnav::geo
