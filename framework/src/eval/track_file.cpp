#include "pdrnav/eval/track_file.hpp"

#include <utility>

#include "csv_table.hpp"

namespace pdrnav::eval {

std::vector<TrackRow> read_track_csv(const std::string& path) {
  detail::CsvTable csv(path);
  const auto ct = csv.column("t");
  const auto cx = csv.column("x");
  const auto cy = csv.column("y");
  const auto cz = csv.column("z");
  const auto ch = csv.column("heading_deg");
  const auto cc = csv.find_column("context");
  const auto cs = csv.find_column("source");
  const auto clat = csv.find_column("lat_deg");
  const auto clon = csv.find_column("lon_deg");
  const auto calt = csv.find_column("alt_m");
  const int geodetic_columns = !!clat + !!clon + !!calt;
  if (geodetic_columns != 0 && geodetic_columns != 3)
    csv.fail("the geodetic columns go together: lat_deg, lon_deg and alt_m, or none of them");
  std::vector<TrackRow> track;
  while (csv.next_row()) {
    TrackRow p;
    p.t = csv.number(ct);
    p.x = csv.number(cx);
    p.y = csv.number(cy);
    p.z = csv.number(cz);
    p.heading_deg = csv.number(ch);
    if (cc) p.context = csv.text(*cc);
    if (cs) p.source = csv.text(*cs);
    if (geodetic_columns == 3) {
      p.geodetic = true;
      p.lat_deg = csv.number(*clat);
      p.lon_deg = csv.number(*clon);
      p.alt_m = csv.number(*calt);
      if (!(p.lat_deg >= -90.0 && p.lat_deg <= 90.0)) csv.fail("column 'lat_deg': latitude out of [-90, 90]");
      if (!(p.lon_deg >= -180.0 && p.lon_deg <= 180.0)) csv.fail("column 'lon_deg': longitude out of [-180, 180]");
    }
    // Scoring pairs footfalls with strides by time; out-of-order rows would pair wrongly.
    if (!track.empty() && !(p.t > track.back().t)) csv.fail("column 't': time does not increase");
    track.push_back(std::move(p));
  }
  return track;
}

}  // namespace pdrnav::eval
