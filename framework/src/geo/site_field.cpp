#include "pdrnav/geo/site_field.hpp"

#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace pdrnav::geo {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double parse_number(std::string_view s, const char* what) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty())
    throw std::invalid_argument(std::string(what) + " '" + std::string(s) + "' is not a number");
  return v;
}

}  // namespace

void validate_site(const Site& s) {
  if (!(s.latitude_deg >= -90.0 && s.latitude_deg <= 90.0)) throw std::invalid_argument("latitude must be in [-90, 90] deg");
  if (!(s.longitude_deg >= -180.0 && s.longitude_deg <= 360.0))
    throw std::invalid_argument("longitude must be in [-180, 360] deg");
  if (!(s.altitude_m >= -1000.0 && s.altitude_m <= 100000.0))
    throw std::invalid_argument("altitude must be in [-1000, 100000] m");
  (void)decimal_year_from_iso_date(s.date);
}

Site parse_site(std::string_view text) {
  std::vector<std::string_view> parts;
  for (std::size_t start = 0;;) {
    const std::size_t comma = text.find(',', start);
    parts.push_back(text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (parts.size() != 4)
    throw std::invalid_argument("expected LAT,LON,ALT_M,DATE (4 comma-separated parts), got " + std::to_string(parts.size()));
  Site s;
  s.latitude_deg = parse_number(parts[0], "latitude");
  s.longitude_deg = parse_number(parts[1], "longitude");
  s.altitude_m = parse_number(parts[2], "altitude");
  s.date = std::string(parts[3]);
  validate_site(s);
  return s;
}

SiteField site_field(const Site& site, const IgrfModel& model) {
  SiteField f;
  f.site = site;
  f.decimal_year = decimal_year_from_iso_date(site.date);
  const MagneticField b = model.field_geodetic(site.latitude_deg, site.longitude_deg, site.altitude_m, f.decimal_year);
  f.declination_rad = b.declination_deg * kDeg;
  f.inclination_rad = b.inclination_deg * kDeg;
  f.total_uT = b.total_nT / 1000.0;
  f.horizontal_uT = b.horizontal_nT / 1000.0;
  f.enu_uT = Eigen::Vector3d(b.east_nT, b.north_nT, -b.down_nT) / 1000.0;
  return f;
}

}  // namespace pdrnav::geo
