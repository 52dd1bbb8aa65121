// `pdrnav igrf`: the IGRF-14 main field at one geodetic point and date.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "pdrnav/common/json_provenance.hpp"
#include "pdrnav/geo/igrf_model.hpp"
#include "pdrnav/geo/site_field.hpp"

namespace pdrnav::cli {

namespace {
struct IgrfOptions {
  double lat_deg = 0;
  double lon_deg = 0;
  double alt_m = 0;
  double year = 0;
  std::string date;
  std::string coeffs;
  bool json = false;
};

std::string table(const IgrfOptions& o, double year, const geo::MagneticField& f) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "IGRF-14 at %.5f deg, %.5f deg, %.1f m (WGS84), %.4f\n"
                "  north X        %10.1f nT\n"
                "  east Y         %10.1f nT\n"
                "  down Z         %10.1f nT\n"
                "  horizontal H   %10.1f nT\n"
                "  total F        %10.1f nT\n"
                "  declination D  %10.2f deg\n"
                "  inclination I  %10.2f deg\n",
                o.lat_deg, o.lon_deg, o.alt_m, year, f.north_nT, f.east_nT, f.down_nT,
                f.horizontal_nT, f.total_nT, f.declination_deg, f.inclination_deg);
  return buf;
}

// The vocabulary of the simulator's meta.json: a site object, the decimal year, an igrf object.
std::string json(const IgrfOptions& o, double year, const std::string& coeffs, const geo::MagneticField& f) {
  JsonWriter w;
  w.begin_object();
  write_json_provenance(w);
  const geo::Site site{o.lat_deg, o.lon_deg, o.alt_m, o.date};
  geo::write_site_json(w, &site);
  w.field("decimal_year", year);
  w.key("igrf").begin_object().field("model", "IGRF-14").field("coefficients", coeffs);
  // Below the model's accuracy (several nT), more digits are noise.
  w.key("north_nT").fixed(f.north_nT, 2);
  w.key("east_nT").fixed(f.east_nT, 2);
  w.key("down_nT").fixed(f.down_nT, 2);
  w.key("horizontal_nT").fixed(f.horizontal_nT, 2);
  w.key("total_nT").fixed(f.total_nT, 2);
  w.key("declination_deg").fixed(f.declination_deg, 4);
  w.key("inclination_deg").fixed(f.inclination_deg, 4);
  w.end_object().end_object();
  return w.str();
}
}  // namespace

void add_igrf_command(CLI::App& app) {
  auto opt = std::make_shared<IgrfOptions>();
  auto* cmd = app.add_subcommand("igrf", "IGRF-14 geomagnetic main field at a WGS84 point and date");
  cmd->add_option("--lat", opt->lat_deg, "Geodetic latitude (deg, WGS84)")->required()->check(finite_number())->check(CLI::Range(-90.0, 90.0));
  cmd->add_option("--lon", opt->lon_deg, "Longitude (deg, east positive)")->required()->check(finite_number())->check(CLI::Range(-360.0, 360.0));
  cmd->add_option("--alt-m", opt->alt_m, "Height above the WGS84 ellipsoid (m)")->capture_default_str()->check(finite_number());
  auto* when = cmd->add_option_group("date", "When (exactly one)");
  when->add_option("--year", opt->year, "Decimal year, e.g. 2025.62 (1900-2030)")->check(finite_number());
  when->add_option("--date", opt->date, "Calendar date YYYY-MM-DD (00:00 UTC)");
  when->require_option(1);
  cmd->add_option("--coeffs", opt->coeffs,
                  "Coefficient table (default: $PDRNAV_IGRF_COEFFS, then the installed igrf14coeffs.txt)");
  cmd->add_flag("--json", opt->json, "Print one JSON object instead of a table");
  cmd->callback([opt] {
    const double year = opt->date.empty() ? opt->year : geo::decimal_year_from_iso_date(opt->date);
    const std::string path = geo::locate_igrf_coefficients(opt->coeffs);
    const auto model = geo::IgrfModel::load(path);
    const auto field = model.field_geodetic(opt->lat_deg, opt->lon_deg, opt->alt_m, year);
    std::cout << (opt->json ? json(*opt, year, path, field) + "\n" : table(*opt, year, field)) << std::flush;
  });
}

}  // namespace pdrnav::cli
