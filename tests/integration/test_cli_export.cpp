// `pdrnav run --origin` and `pdrnav export`: the real walk 32 placed on WGS84, exported to
// KML, GeoJSON and GPX, and read back by a real consumer, GDAL's ogrinfo (Debian gdal-bin):
// feature counts, every coordinate within 1 mm of the track, times and properties. Bad inputs
// end with one line and a non-zero exit, and leave no output behind.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "pdrnav/eval/track_file.hpp"
#include "pdrnav/export/utc_time.hpp"
#include "pdrnav/geo/local_geodetic_frame.hpp"
#include "pdrnav/io/track_csv_writer.hpp"
#include "scratch_dir_test.hpp"

namespace pdrnav {
namespace {

namespace fs = std::filesystem;
using testing::run_cli;

// Near Lausanne; walk 33 is placed 2 km away to tell the tracks apart.
constexpr const char* kOrigin = "46.5191,6.5668,380";
const geo::GeodeticPoint kOriginPoint{46.5191, 6.5668, 380.0};
constexpr const char* kOrigin2 = "46.5370,6.5800,450.5";
const geo::GeodeticPoint kOriginPoint2{46.5370, 6.5800, 450.5};
constexpr const char* kStartUtc = "2026-12-15T09:30:00Z";

struct OgrFeature {
  std::string layer, geometry;                   // "LINESTRING Z", "POINT", ...
  std::vector<std::array<double, 3>> coords;     // lon, lat, alt (NaN without one)
  std::map<std::string, std::string> fields;
};

struct OgrOutput {
  int status = -1;
  std::string driver, text;
  std::vector<OgrFeature> features;
};

// Runs ogrinfo on `file` (all layers, or `layer`) and parses its feature dump.
OgrOutput ogrinfo(const std::string& file, const std::string& layer = "") {
  OgrOutput out;
  const std::string cmd = "ogrinfo -ro " + (layer.empty() ? std::string("-al ") : std::string()) + "'" + file + "' " +
                          layer + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return out;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) out.text.append(buf.data(), n);
  const int status = ::pclose(pipe);
  out.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  // Plain string matching, not <regex>: GCC 12's std::regex warns falsely
  // (-Wmaybe-uninitialized) in the sanitized build.
  const auto after = [](const std::string& text, const std::string& prefix) -> std::optional<std::string> {
    if (text.rfind(prefix, 0) != 0) return std::nullopt;
    return text.substr(prefix.size());
  };
  if (const auto d = out.text.find("using driver `"); d != std::string::npos) {
    const std::size_t from = d + std::strlen("using driver `"), to = out.text.find('\'', from);
    if (to != std::string::npos) out.driver = out.text.substr(from, to - from);
  }
  std::istringstream lines(out.text);
  std::string line;
  while (std::getline(lines, line)) {
    // OGRFeature(LAYER):N
    if (const auto rest = after(line, "OGRFeature("); rest && rest->find("):") != std::string::npos) {
      out.features.push_back({rest->substr(0, rest->rfind("):")), "", {}, {}});
      continue;
    }
    const auto body = after(line, "  ");
    if (out.features.empty() || !body || body->empty() || (*body)[0] == ' ') continue;
    // "  [MULTI]POINT|LINESTRING[ Z] (...)"
    const std::size_t paren = body->find(" (");
    const std::string kind = paren == std::string::npos ? std::string() : body->substr(0, paren);
    const std::string base = kind.rfind("MULTI", 0) == 0 ? kind.substr(5) : kind;
    if ((base == "POINT" || base == "LINESTRING" || base == "POINT Z" || base == "LINESTRING Z") && body->back() == ')') {
      OgrFeature& f = out.features.back();
      f.geometry = kind;
      std::string list = body->substr(paren + 2, body->size() - paren - 3);
      for (char& c : list)
        if (c == '(' || c == ')') c = ' ';
      std::istringstream tuples(list);
      std::string tuple;
      while (std::getline(tuples, tuple, ',')) {
        std::istringstream v(tuple);
        std::array<double, 3> p{std::nan(""), std::nan(""), std::nan("")};
        v >> p[0] >> p[1];
        if (!(v >> p[2])) p[2] = std::nan("");
        f.coords.push_back(p);
      }
      continue;
    }
    // "  NAME (Type) = VALUE"
    const std::size_t space = body->find(' '), eq = body->find(") = ");
    if (space != std::string::npos && eq != std::string::npos && space < eq && body->compare(space, 2, " (") == 0)
      out.features.back().fields[body->substr(0, space)] = body->substr(eq + 4);
  }
  return out;
}

bool have_ogrinfo() {
  static const bool have = std::system("ogrinfo --version > /dev/null 2>&1") == 0;
  return have;
}

#define REQUIRE_OGRINFO()                                                                                          \
  ASSERT_TRUE(have_ogrinfo()) << "ogrinfo (GDAL) is not installed: these tests read the exports back with it; "   \
                                 "install Debian's gdal-bin (tools/setup.sh test mode does)"

std::vector<const OgrFeature*> of_type(const OgrOutput& o, const std::string& geometry) {
  std::vector<const OgrFeature*> out;
  for (const auto& f : o.features)
    if (f.geometry == geometry) out.push_back(&f);
  return out;
}

// ENU distance (m) between what a reader got and the track's own x,y,z; without an altitude
// (GPX lines are 2D) only the horizontal.
double distance_to_track(const geo::LocalGeodeticFrame& frame, const std::array<double, 3>& lon_lat_alt,
                         const eval::TrackRow& row) {
  const bool has_alt = !std::isnan(lon_lat_alt[2]);
  const Eigen::Vector3d enu = frame.to_enu({lon_lat_alt[1], lon_lat_alt[0], has_alt ? lon_lat_alt[2] : row.alt_m});
  const double d = (enu - Eigen::Vector3d(row.x, row.y, has_alt ? row.z : enu.z())).norm();
  // A coordinate the parser missed must fail the test, not vanish in std::max.
  return std::isfinite(d) ? d : std::numeric_limits<double>::infinity();
}

// GDAL's way of showing a time: "2026/12/15 09:30:01.4+00" style, milliseconds dropped when 0.
std::string gdal_time(double posix_s) {
  std::string s = format_utc_time(posix_s);  // 2026-12-15T09:30:01.400Z
  s[4] = s[7] = '/';
  s[10] = ' ';
  s.pop_back();
  if (s.ends_with(".000")) s.resize(s.size() - 4);
  return s + "+00";
}

class CliExport : public testing::ScratchDirTest {
 protected:
  // pdrnav run on a bundled LORD walk; returns the track's path.
  std::string run_walk(const std::string& walk, const std::string& extra) {
    const std::string track = (dir_ / ("w" + walk + ".csv")).string();
    const auto r = run_cli("run --config " + std::string(PDRNAV_CONFIG_DIR) + "/pdr-only.yaml --sensor lord-3dm-gx5-25 --input " +
                           std::string(PDRNAV_TEST_DATA_DIR) + "/lord-3dm-gx5-25/SensorConnectData_" + walk +
                           ".csv.gz --no-progress --output '" + track + "' " + extra);
    EXPECT_EQ(r.status, 0) << r.output;
    return track;
  }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  static void expect_one_line_error(const testing::CliRun& r, const std::string& what) {
    EXPECT_NE(r.status, 0) << r.output;
    EXPECT_NE(r.status, -1) << "crashed: " << r.output;
    EXPECT_NE(r.output.find(what), std::string::npos) << r.output;
    ASSERT_FALSE(r.output.empty());
    EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << "more than one line: " << r.output;
  }
};

TEST_F(CliExport, RunWithAnOriginWritesLatLonColumnsThatMatchItsTrackWithinAMillimetre) {
  const std::string track = run_walk("32", std::string("--origin ") + kOrigin);
  std::ifstream in(track);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, TrackCsvWriter::header() + std::string(",lat_deg,lon_deg,alt_m"));
  const auto rows = eval::read_track_csv(track);
  ASSERT_GT(rows.size(), 50u);
  const geo::LocalGeodeticFrame frame(kOriginPoint);
  double worst = 0.0, farthest_deg = 0.0;
  for (const auto& r : rows) {
    ASSERT_TRUE(r.geodetic);
    worst = std::max(worst, distance_to_track(frame, {r.lon_deg, r.lat_deg, r.alt_m}, r));
    farthest_deg = std::max(farthest_deg, std::hypot(r.lat_deg - kOriginPoint.lat_deg,
                                                     (r.lon_deg - kOriginPoint.lon_deg) * std::cos(46.5 * std::numbers::pi / 180)));
  }
  EXPECT_LT(worst, 1e-3);
  // An 80-m walk that goes some 20 m from its start: ~2e-4 deg on the map.
  EXPECT_GT(farthest_deg, 1e-4);
}

TEST_F(CliExport, OriginFromTheDeploymentAndTheOptionOverridesIt) {
  const std::string config = write("deploy.yaml", std::string("version: 1\norigin:\n  lat_deg: ") +
                                                      std::to_string(kOriginPoint2.lat_deg) + "\n  lon_deg: " +
                                                      std::to_string(kOriginPoint2.lon_deg) + "\n  alt_m: 450.5\n");
  const std::string run = "run --config " + config + " --sensor lord-3dm-gx5-25 --no-progress --input " +
                          std::string(PDRNAV_TEST_DATA_DIR) + "/lord-3dm-gx5-25/SensorConnectData_32.csv.gz --output ";
  ASSERT_EQ(run_cli(run + path("cfg.csv")).status, 0);
  const auto from_config = eval::read_track_csv(path("cfg.csv"));
  ASSERT_TRUE(from_config.front().geodetic);
  EXPECT_NEAR(from_config.front().lat_deg, kOriginPoint2.lat_deg, 1e-7);
  EXPECT_NEAR(from_config.front().alt_m, 450.5, 0.01);
  ASSERT_EQ(run_cli(run + path("opt.csv") + " --origin " + kOrigin).status, 0);
  const auto from_option = eval::read_track_csv(path("opt.csv"));
  EXPECT_NEAR(from_option.front().lat_deg, kOriginPoint.lat_deg, 1e-7);
  EXPECT_NEAR(from_option.front().lon_deg, kOriginPoint.lon_deg, 1e-7);

  // A site is not an origin: the header stays exactly as without one.
  const std::string site = write("site.yaml", "version: 1\nsite:\n  lat_deg: 46.5\n  lon_deg: 6.5\n  date: 2025-10-01\n");
  ASSERT_EQ(run_cli("run --config " + site + " --sensor lord-3dm-gx5-25 --no-progress --input " +
                    std::string(PDRNAV_TEST_DATA_DIR) + "/lord-3dm-gx5-25/SensorConnectData_32.csv.gz --output " +
                    path("site.csv"))
                .status,
            0);
  std::ifstream in(path("site.csv"));
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, TrackCsvWriter::header());

  const std::string bad = write("bad.yaml", "version: 1\norigin:\n  lat_deg: 95\n  lon_deg: 6.5\n");
  const auto r = run_cli("run --config " + bad + " --input x.csv --output " + path("x.csv"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("bad.yaml:3: origin.lat_deg"), std::string::npos) << r.output;
  const auto opt = run_cli("run --config " + config + " --input x.csv --output " + path("x.csv") + " --origin 46.5,190");
  EXPECT_NE(opt.status, 0);
  EXPECT_NE(opt.output.find("--origin"), std::string::npos) << opt.output;
  EXPECT_NE(opt.output.find("longitude"), std::string::npos) << opt.output;
}

TEST_F(CliExport, KmlGeoJsonAndGpxOfWalk32ReadBackByGdalWithinAMillimetre) {
  REQUIRE_OGRINFO();
  const std::string track = run_walk("32", std::string("--origin ") + kOrigin);
  const auto rows = eval::read_track_csv(track);
  ASSERT_GT(rows.size(), 50u);
  const std::size_t n = rows.size();
  const geo::LocalGeodeticFrame frame(kOriginPoint);
  const double epoch = parse_utc_time(kStartUtc);
  const auto r = run_cli("export '" + track + "' --kml " + path("w.kml") + " --geojson " + path("w.geojson") + " --gpx " +
                         path("w.gpx") + " --name walker-32 --color '#ff8000' --start-utc " + kStartUtc + " --json");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_DOUBLE_EQ(testing::json_number(r.output, "footfalls"), static_cast<double>(n));
  EXPECT_NE(r.output.find("\"placed_by\":\"columns\""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"warnings\":[]"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("pdrnav: warning"), std::string::npos) << r.output;

  // KML: one gx:Track read as a line (LIBKML; GDAL's plain KML driver skips gx:Track), start and end points.
  const OgrOutput kml = ogrinfo(path("w.kml"));
  ASSERT_EQ(kml.status, 0) << kml.text;
  EXPECT_EQ(kml.driver, "LIBKML") << "GDAL's LIBKML driver reads gx:Track; ogrinfo used " << kml.driver;
  const auto lines = of_type(kml, "LINESTRING Z");
  const auto points = of_type(kml, "POINT Z");
  ASSERT_EQ(lines.size(), 1u) << kml.text.substr(0, 3000);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(kml.features.size(), 3u);
  ASSERT_EQ(lines[0]->coords.size(), n);
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i) worst = std::max(worst, distance_to_track(frame, lines[0]->coords[i], rows[i]));
  EXPECT_LT(worst, 1e-3) << "KML line";
  EXPECT_EQ(lines[0]->fields.at("Name"), "walker-32");
  EXPECT_EQ(lines[0]->fields.at("begin"), gdal_time(epoch + rows.front().t));
  EXPECT_EQ(lines[0]->fields.at("end"), gdal_time(epoch + rows.back().t));
  EXPECT_EQ(points[0]->fields.at("Name"), "walker-32 start");
  EXPECT_LT(distance_to_track(frame, points[0]->coords.at(0), rows.front()), 1e-3);
  EXPECT_EQ(points[1]->fields.at("Name"), "walker-32 end");
  EXPECT_LT(distance_to_track(frame, points[1]->coords.at(0), rows.back()), 1e-3);
  std::ifstream kml_file(path("w.kml"));
  const std::string kml_text((std::istreambuf_iterator<char>(kml_file)), std::istreambuf_iterator<char>());
  EXPECT_NE(kml_text.find("<color>ff0080ff</color>"), std::string::npos) << "#ff8000 as KML aabbggrr";

  // GeoJSON: the line and a point per footfall with its properties.
  const OgrOutput gj = ogrinfo(path("w.geojson"));
  ASSERT_EQ(gj.status, 0) << gj.text.substr(0, 3000);
  EXPECT_EQ(gj.driver, "GeoJSON");
  const auto gj_lines = of_type(gj, "LINESTRING Z");
  const auto gj_points = of_type(gj, "POINT Z");
  ASSERT_EQ(gj_lines.size(), 1u);
  ASSERT_EQ(gj_points.size(), n);
  EXPECT_EQ(gj.features.size(), n + 1);
  EXPECT_EQ(gj_lines[0]->fields.at("stroke"), "#ff8000");
  EXPECT_EQ(gj_lines[0]->fields.at("name"), "walker-32");
  ASSERT_EQ(gj_lines[0]->coords.size(), n);
  worst = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    worst = std::max(worst, distance_to_track(frame, gj_lines[0]->coords[i], rows[i]));
    const OgrFeature& p = *gj_points[i];
    worst = std::max(worst, distance_to_track(frame, p.coords.at(0), rows[i]));
    EXPECT_EQ(p.fields.at("kind"), "footfall");
    EXPECT_EQ(std::stoul(p.fields.at("index")), i);
    EXPECT_NEAR(std::stod(p.fields.at("t")), rows[i].t, 1e-9);
    EXPECT_NEAR(std::stod(p.fields.at("heading_deg")), rows[i].heading_deg, 1e-9);
    EXPECT_EQ(p.fields.at("source"), "pdr");
    EXPECT_EQ(p.fields.at("time"), gdal_time(epoch + rows[i].t));
  }
  EXPECT_LT(worst, 1e-3) << "GeoJSON";

  // GPX: one track of n points with elevation and time.
  const OgrOutput gpx_tracks = ogrinfo(path("w.gpx"), "tracks");
  ASSERT_EQ(gpx_tracks.status, 0) << gpx_tracks.text.substr(0, 3000);
  EXPECT_EQ(gpx_tracks.driver, "GPX");
  ASSERT_EQ(gpx_tracks.features.size(), 1u);
  EXPECT_EQ(gpx_tracks.features[0].fields.at("name"), "walker-32");
  ASSERT_EQ(gpx_tracks.features[0].coords.size(), n);
  const OgrOutput gpx_points = ogrinfo(path("w.gpx"), "track_points");
  ASSERT_EQ(gpx_points.features.size(), n);
  worst = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    worst = std::max(worst, distance_to_track(frame, gpx_tracks.features[0].coords[i], rows[i]));
    const OgrFeature& p = gpx_points.features[i];
    std::array<double, 3> c = p.coords.at(0);
    c[2] = std::stod(p.fields.at("ele"));
    worst = std::max(worst, distance_to_track(frame, c, rows[i]));
    EXPECT_EQ(p.fields.at("time"), gdal_time(epoch + rows[i].t));
  }
  EXPECT_LT(worst, 1e-3) << "GPX";
}

TEST_F(CliExport, TwoTracksInOneFileGiveTwoLines) {
  REQUIRE_OGRINFO();
  const std::string a = run_walk("32", std::string("--origin ") + kOrigin);
  const std::string b = run_walk("33", "");  // no origin: placed by export's --origin
  const auto rows_a = eval::read_track_csv(a);
  const auto rows_b = eval::read_track_csv(b);
  ASSERT_FALSE(rows_b.front().geodetic);
  const auto r = run_cli("export '" + a + "' '" + b + "' --origin " + kOrigin2 + " --kml " + path("two.kml") +
                         " --geojson " + path("two.geojson") + " --gpx " + path("two.gpx") + " --start-utc " + kStartUtc);
  ASSERT_EQ(r.status, 0) << r.output;
  // Track a keeps its own columns: --origin is for b only, and a warning says so.
  EXPECT_NE(r.output.find("warning: " + a + ": has lat_deg,lon_deg,alt_m columns"), std::string::npos) << r.output;

  const OgrOutput kml = ogrinfo(path("two.kml"));
  const auto lines = of_type(kml, "LINESTRING Z");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(of_type(kml, "POINT Z").size(), 4u);
  EXPECT_EQ(lines[0]->fields.at("Name"), "w32");  // default names: the file stems
  EXPECT_EQ(lines[1]->fields.at("Name"), "w33");
  ASSERT_EQ(lines[1]->coords.size(), rows_b.size());
  const geo::LocalGeodeticFrame frame_a(kOriginPoint), frame_b(kOriginPoint2);
  double worst = 0.0;
  for (std::size_t i = 0; i < rows_b.size(); ++i)
    worst = std::max(worst, distance_to_track(frame_b, lines[1]->coords[i], rows_b[i]));
  for (std::size_t i = 0; i < rows_a.size(); ++i)
    worst = std::max(worst, distance_to_track(frame_a, lines[0]->coords[i], rows_a[i]));
  EXPECT_LT(worst, 1e-3);

  const OgrOutput gj = ogrinfo(path("two.geojson"));
  const auto gj_lines = of_type(gj, "LINESTRING Z");
  ASSERT_EQ(gj_lines.size(), 2u);
  EXPECT_EQ(of_type(gj, "POINT Z").size(), rows_a.size() + rows_b.size());
  // The palette's first two colours: distinct lines.
  EXPECT_EQ(gj_lines[0]->fields.at("stroke"), "#e41a1c");
  EXPECT_EQ(gj_lines[1]->fields.at("stroke"), "#377eb8");

  const OgrOutput gpx = ogrinfo(path("two.gpx"), "tracks");
  ASSERT_EQ(gpx.features.size(), 2u);
  EXPECT_EQ(gpx.features[1].fields.at("name"), "w33");
  EXPECT_EQ(ogrinfo(path("two.gpx"), "track_points").features.size(), rows_a.size() + rows_b.size());
}

TEST_F(CliExport, WithoutStartUtcTimesAreTheTracksOwnClockAndAWarningSaysSo) {
  REQUIRE_OGRINFO();
  const std::string track = run_walk("32", std::string("--origin ") + kOrigin);
  const auto rows = eval::read_track_csv(track);
  const auto r = run_cli("export '" + track + "' --gpx " + path("t.gpx"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("warning: no --start-utc: times are 1970-01-01T00:00:00Z + the track's t"), std::string::npos)
      << r.output;
  const OgrOutput gpx = ogrinfo(path("t.gpx"), "track_points");
  ASSERT_EQ(gpx.features.size(), rows.size());
  EXPECT_EQ(gpx.features[0].fields.at("time"), gdal_time(rows.front().t));
  EXPECT_EQ(gpx.features.back().fields.at("time"), gdal_time(rows.back().t));
}

TEST_F(CliExport, BadInputsEndWithOneLineAndLeaveNoOutput) {
  const std::string placed = run_walk("32", std::string("--origin ") + kOrigin);
  const std::string plain = run_walk("33", "");
  const std::string kml = path("out.kml");

  expect_one_line_error(run_cli("export '" + plain + "' --kml " + kml), plain + ": no lat_deg,lon_deg,alt_m columns");
  EXPECT_NE(run_cli("export '" + plain + "' --kml " + kml).output.find("--origin"), std::string::npos);
  for (const char* origin : {"91,6.5", "46.5,181", "46.5,6.5,nan", "46.5", "north,east"})
    expect_one_line_error(run_cli("export '" + plain + "' --kml " + kml + " --origin " + origin), "--origin: ");
  expect_one_line_error(run_cli("export '" + placed + "' --kml " + kml + " --color bluish"), "--color: colour 'bluish'");
  expect_one_line_error(run_cli("export '" + placed + "' --kml " + kml + " --color '#12345'"), "--color: ");
  expect_one_line_error(run_cli("export '" + placed + "' --kml " + kml + " --start-utc 2026-12-15T09:30:00"),
                        "--start-utc: ");
  expect_one_line_error(run_cli("export '" + placed + "' '" + plain + "' --origin " + kOrigin + " --kml " + kml +
                                " --name only-one"),
                        "--name: 1 given for 2 tracks");
  expect_one_line_error(run_cli("export '" + placed + "'"), "give at least one of --kml, --geojson, --gpx");
  const std::string missing = path("missing.csv");
  expect_one_line_error(run_cli("export '" + missing + "' --kml " + kml), missing + ": cannot open file");
  const std::string broken = write("broken.csv", "t,x,y,heading_deg\n1,0,0,0\n");
  expect_one_line_error(run_cli("export '" + broken + "' --kml " + kml), broken + ":1: missing column 'z'");
  const std::string garbled = write("garbled.csv", "t,x,y,z,heading_deg,lat_deg,lon_deg,alt_m\n1,0,0,0,0,46.5,6.5,0\n2,0,0,0,0,46.5,abc,0\n");
  expect_one_line_error(run_cli("export '" + garbled + "' --kml " + kml), garbled + ":3: column 'lon_deg'");
  const std::string single = write("single.csv", "t,x,y,z,heading_deg,lat_deg,lon_deg,alt_m\n1,0,0,0,0,46.5,6.5,0\n");
  expect_one_line_error(run_cli("export '" + single + "' --kml " + kml), single + ": 1 footfalls");
  EXPECT_FALSE(fs::exists(kml));

  // An output that is an input is refused before anything is written.
  const std::string before = [&] {
    std::ifstream in(placed);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }();
  expect_one_line_error(run_cli("export '" + placed + "' --gpx '" + placed + "'"), "refusing to overwrite it");
  std::ifstream in(placed);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()), before);

  // A good export, then one that fails on its second track: the first file is untouched and
  // no temporary file is left.
  ASSERT_EQ(run_cli("export '" + placed + "' --kml " + kml).status, 0);
  const auto good_time = fs::last_write_time(kml);
  const auto good_size = fs::file_size(kml);
  expect_one_line_error(run_cli("export '" + placed + "' '" + plain + "' --kml " + kml), plain + ": ");
  EXPECT_EQ(fs::file_size(kml), good_size);
  EXPECT_EQ(fs::last_write_time(kml), good_time);
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  // A folder that does not exist: one line naming the output.
  const std::string nowhere = path("no/such/dir/x.kml");
  expect_one_line_error(run_cli("export '" + placed + "' --kml " + nowhere + " --start-utc " + kStartUtc),
                        nowhere + ": cannot write");
}

}  // namespace
}  // namespace pdrnav
