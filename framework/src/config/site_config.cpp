#include "pdrnav/config/site_config.hpp"

#include <exception>
#include <string>

namespace pdrnav {

geo::Site read_site(const ConfigNode& site, const std::optional<geo::Site>& defaults) {
  if (!site.is_map()) site.fail("", "expected a mapping {lat_deg, lon_deg, alt_m, date}");
  for (const auto& [old_key, key] : {std::pair{"latitude_deg", "lat_deg"}, {"longitude_deg", "lon_deg"}, {"altitude_m", "alt_m"}})
    if (site.has(old_key)) site.fail(old_key, std::string("is spelled ") + key + " (one spelling for every site)");
  const geo::Site d = defaults.value_or(geo::Site{});
  geo::Site s;
  s.latitude_deg = site.number("lat_deg", d.latitude_deg, -90.0, 90.0);
  s.longitude_deg = site.number("lon_deg", d.longitude_deg, -180.0, 360.0);
  s.altitude_m = site.number("alt_m", d.altitude_m, -1000.0, 100000.0);
  s.date = site.text("date", d.date);
  if (!defaults)
    for (const char* key : {"lat_deg", "lon_deg", "date"})
      if (!site.has(key)) site.fail(key, "is required in a site");
  try {
    geo::validate_site(s);
  } catch (const std::exception& e) {
    site.fail("date", std::string("expected YYYY-MM-DD: ") + e.what());
  }
  site.reject_unknown_keys();
  return s;
}

}  // namespace pdrnav
