#pragma once
// The deployment site (where and when a walk happens) and its reference geomagnetic field
// from IGRF-14, in pdrnav's units (uT, radians, ENU). The host computes it once per run and
// hands it to the heading aids (ABI 1.1 site_field): declination turns a magnetic heading
// into a true one, F and I are the disturbance detector's reference.
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "pdrnav/common/json_writer.hpp"
#include "pdrnav/geo/igrf_model.hpp"

namespace pdrnav::geo {

struct Site {
  double latitude_deg = 0.0;   // WGS84
  double longitude_deg = 0.0;
  double altitude_m = 0.0;     // above the ellipsoid
  std::string date;            // YYYY-MM-DD
};

struct SiteField {
  Site site;
  double decimal_year = 0.0;
  double declination_rad = 0.0;  // east of true north
  double inclination_rad = 0.0;  // positive down
  double total_uT = 0.0;
  double horizontal_uT = 0.0;
  Eigen::Vector3d enu_uT = Eigen::Vector3d::Zero();
};

// "LAT,LON,ALT_M,DATE", e.g. "32.96,-116.58,1500,2025-10-01" (the --site option). Throws
// std::invalid_argument saying which part is wrong.
Site parse_site(std::string_view text);

// Checks ranges and the date; throws std::invalid_argument.
void validate_site(const Site& site);

// "site": {"lat_deg", "lon_deg", "alt_m", "date"}, the spelling of the deployment's site:,
// or "site": null: the one JSON vocabulary of every command and meta.json.
void write_site_json(JsonWriter& w, const Site* site);

// IGRF-14 at the site. Throws std::out_of_range for a date outside the model's span.
SiteField site_field(const Site& site, const IgrfModel& model);

}  // namespace pdrnav::geo
