#include "pdrnav/geo/site_field.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "comma_fields.hpp"

namespace pdrnav::geo {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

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
  const std::vector<std::string_view> parts = detail::split_commas(text);
  if (parts.size() != 4)
    throw std::invalid_argument("expected LAT,LON,ALT_M,DATE (4 comma-separated parts), got " + std::to_string(parts.size()));
  Site s;
  s.latitude_deg = detail::parse_number(parts[0], "latitude");
  s.longitude_deg = detail::parse_number(parts[1], "longitude");
  s.altitude_m = detail::parse_number(parts[2], "altitude");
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

void write_site_json(JsonWriter& w, const Site* site) {
  w.key("site");
  if (!site) {
    w.null();
    return;
  }
  w.begin_object()
      .field("lat_deg", site->latitude_deg)
      .field("lon_deg", site->longitude_deg)
      .field("alt_m", site->altitude_m);
  if (site->date.empty()) {
    w.key("date").null();
  } else {
    w.field("date", site->date);
  }
  w.end_object();
}

}  // namespace pdrnav::geo
