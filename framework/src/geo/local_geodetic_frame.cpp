#include "pdrnav/geo/local_geodetic_frame.hpp"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "comma_fields.hpp"

namespace pdrnav::geo {

void validate_geodetic_point(const GeodeticPoint& p) {
  if (!(p.lat_deg >= -90.0 && p.lat_deg <= 90.0)) throw std::invalid_argument("latitude must be in [-90, 90] deg");
  if (!(p.lon_deg >= -180.0 && p.lon_deg <= 180.0)) throw std::invalid_argument("longitude must be in [-180, 180] deg");
  if (!std::isfinite(p.alt_m)) throw std::invalid_argument("altitude must be a finite number of metres");
}

GeodeticPoint parse_geodetic_point(std::string_view text) {
  const std::vector<std::string_view> parts = detail::split_commas(text);
  if (parts.size() != 2 && parts.size() != 3)
    throw std::invalid_argument("expected LAT,LON[,ALT_M] (2 or 3 comma-separated numbers), got " +
                                std::to_string(parts.size()) + " parts");
  GeodeticPoint p;
  p.lat_deg = detail::parse_number(parts[0], "latitude");
  p.lon_deg = detail::parse_number(parts[1], "longitude");
  if (parts.size() == 3) p.alt_m = detail::parse_number(parts[2], "altitude");
  validate_geodetic_point(p);
  return p;
}

LocalGeodeticFrame::LocalGeodeticFrame(const GeodeticPoint& origin) : origin_(origin) {
  validate_geodetic_point(origin);
  projection_ = std::make_shared<const GeographicLib::LocalCartesian>(origin.lat_deg, origin.lon_deg, origin.alt_m,
                                                                      GeographicLib::Geocentric::WGS84());
}

GeodeticPoint LocalGeodeticFrame::to_geodetic(const Eigen::Vector3d& enu_m) const {
  GeodeticPoint p;
  projection_->Reverse(enu_m.x(), enu_m.y(), enu_m.z(), p.lat_deg, p.lon_deg, p.alt_m);
  return p;
}

Eigen::Vector3d LocalGeodeticFrame::to_enu(const GeodeticPoint& p) const {
  Eigen::Vector3d enu;
  projection_->Forward(p.lat_deg, p.lon_deg, p.alt_m, enu.x(), enu.y(), enu.z());
  return enu;
}

}  // namespace pdrnav::geo
