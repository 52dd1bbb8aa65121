#pragma once
// The `site:` mapping, spelled one way in deployments and simulator scenarios alike:
//   site: {lat_deg: 32.9645, lon_deg: -116.5785, alt_m: 1500, date: 2025-10-01}
// (WGS84 degrees, metres above the ellipsoid, the day of the walk for IGRF-14).
#include <optional>

#include "pdrnav/config/config_node.hpp"
#include "pdrnav/geo/site_field.hpp"

namespace pdrnav {

// Without defaults lat_deg, lon_deg and date are required (a deployment); with them every key
// is optional (a scenario). Errors throw ConfigError with the key path; the pre-1.x spellings
// latitude_deg/longitude_deg/altitude_m get an error naming the new key.
geo::Site read_site(const ConfigNode& site, const std::optional<geo::Site>& defaults = std::nullopt);

}  // namespace pdrnav
