// The parts of `pdrnav export` and of the geodetic track: colours, UTC times, the track
// reader's geodetic columns, the deployment's origin: key, and XML that stays well-formed
// whatever text a track carries (read back with tinyxml2).
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "pdrnav/common/error.hpp"
#include "pdrnav/config/run_config.hpp"
#include "pdrnav/eval/track_file.hpp"
#include "pdrnav/export/geojson_track_exporter.hpp"
#include "pdrnav/export/gpx_track_exporter.hpp"
#include "pdrnav/export/kml_track_exporter.hpp"
#include "pdrnav/export/track_color.hpp"
#include "pdrnav/export/utc_time.hpp"
#include "scratch_dir_test.hpp"

namespace pdrnav {
namespace {

TEST(TrackColor, HexAndNamesBecomeKmlAabbggrr) {
  EXPECT_EQ(TrackColor::parse("#ff8000").kml(), "ff0080ff");
  EXPECT_EQ(TrackColor::parse("FF8000").rgb_hex(), "#ff8000");
  EXPECT_EQ(TrackColor::parse("Red").rgb_hex(), "#e41a1c");
  EXPECT_EQ(TrackColor::parse("black").kml(), "ff000000");
  EXPECT_EQ(TrackColor::palette(0), TrackColor::parse("red"));
  EXPECT_EQ(TrackColor::palette(TrackColor::palette_size()), TrackColor::palette(0));
  EXPECT_NE(TrackColor::palette(1), TrackColor::palette(0));
  for (const char* bad : {"", "#ff80", "#ff80000", "#gg0000", "bluish", "#ff 000"})
    EXPECT_THROW(TrackColor::parse(bad), std::invalid_argument) << bad;
}

TEST(UtcTime, ParsesIso8601AndFormatsToTheMillisecond) {
  EXPECT_DOUBLE_EQ(parse_utc_time("1970-01-01T00:00:00Z"), 0.0);
  // 2026-12-15 is day 20802 since 1970-01-01.
  EXPECT_DOUBLE_EQ(parse_utc_time("2026-12-15T09:30:00Z"), 20802 * 86400.0 + 9.5 * 3600.0);
  EXPECT_DOUBLE_EQ(parse_utc_time("2026-12-15T10:30:00+01:00"), parse_utc_time("2026-12-15T09:30:00Z"));
  EXPECT_DOUBLE_EQ(parse_utc_time("2026-12-15T04:00:00-05:30"), parse_utc_time("2026-12-15T09:30:00Z"));
  EXPECT_NEAR(parse_utc_time("2024-02-29T23:59:59.25Z") - parse_utc_time("2024-03-01T00:00:00Z"), -0.75, 1e-6);
  EXPECT_EQ(format_utc_time(parse_utc_time("2026-12-15T09:30:00Z") + 61.2505), "2026-12-15T09:31:01.251Z");
  EXPECT_EQ(format_utc_time(59.9996), "1970-01-01T00:01:00.000Z");
  EXPECT_EQ(format_utc_time(-0.5), "1969-12-31T23:59:59.500Z");
  for (const char* bad : {"2026-12-15T09:30:00", "2026-12-15", "2026-02-30T00:00:00Z", "2026-12-15T24:00:00Z",
                          "2026-12-15 09:30:00Z", "26-12-15T09:30:00Z", "2026-12-15T09:30:00.Z", "1899-12-31T00:00:00Z",
                          "2026-12-15T09:30:00+1:00", "2026-12-15T09:30:00ZZ"})
    EXPECT_THROW(parse_utc_time(bad), std::invalid_argument) << bad;
  EXPECT_THROW(format_utc_time(1e15), std::out_of_range);
}

class GeodeticTrackFile : public testing::ScratchDirTest {};

TEST_F(GeodeticTrackFile, ReadsTheGeodeticColumnsAndTheSource) {
  const std::string f = write("t.csv",
                              "t,x,y,z,heading_deg,source,context,lat_deg,lon_deg,alt_m\n"
                              "1.0,0,0,0,10,pdr,,46.519100000,6.566800000,380.0000\n"
                              "2.0,0.1,0.7,0,12,mag,outdoor,46.519106296,6.566801305,380.0000\n");
  const auto rows = eval::read_track_csv(f);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_TRUE(rows[1].geodetic);
  EXPECT_DOUBLE_EQ(rows[1].lat_deg, 46.519106296);
  EXPECT_DOUBLE_EQ(rows[1].lon_deg, 6.566801305);
  EXPECT_DOUBLE_EQ(rows[1].alt_m, 380.0);
  EXPECT_EQ(rows[1].source, "mag");
  EXPECT_EQ(rows[1].context, "outdoor");
  const auto plain = eval::read_track_csv(write("p.csv", "t,x,y,z,heading_deg\n1,0,0,0,0\n"));
  EXPECT_FALSE(plain.at(0).geodetic);
}

TEST_F(GeodeticTrackFile, OneGeodeticColumnWithoutTheOthersOrAnImpossibleLatitudeIsAnError) {
  const std::string partial = write("partial.csv", "t,x,y,z,heading_deg,lat_deg,lon_deg\n1,0,0,0,0,46.5,6.5\n");
  try {
    eval::read_track_csv(partial);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(partial + ":1: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("alt_m"), std::string::npos) << e.what();
  }
  const std::string far = write("far.csv", "t,x,y,z,heading_deg,lat_deg,lon_deg,alt_m\n1,0,0,0,0,46.5,6.5,0\n2,0,0,0,0,95,6.5,0\n");
  try {
    eval::read_track_csv(far);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(far + ":3: column 'lat_deg'"), std::string::npos) << e.what();
  }
}

TEST(RunConfigOrigin, ReadsTheOriginAndNamesTheKeyPathOnErrors) {
  const RunConfig c = run_config_from(ConfigNode::parse("origin:\n  lat_deg: 46.5191\n  lon_deg: 6.5668\n", "mem.yaml"));
  ASSERT_TRUE(c.origin);
  EXPECT_DOUBLE_EQ(c.origin->lat_deg, 46.5191);
  EXPECT_DOUBLE_EQ(c.origin->alt_m, 0.0);
  // A site alone never makes an origin: it may be kilometres from the start.
  const RunConfig s = run_config_from(
      ConfigNode::parse("site:\n  lat_deg: 46.5\n  lon_deg: 6.5\n  date: 2025-10-01\n", "mem.yaml"));
  EXPECT_FALSE(s.origin);
  const std::pair<const char*, const char*> bad[] = {
      {"origin:\n  lat_deg: 95\n  lon_deg: 6.5\n", "mem.yaml:2: origin.lat_deg"},
      {"origin:\n  lon_deg: 6.5\n", "origin.lat_deg: required"},
      {"origin:\n  lat_deg: 46\n  lon_deg: 6.5\n  alt: 3\n", "mem.yaml:4: origin.alt: unknown key"},
      {"origin:\n  lat_deg: 46\n  lon_deg: 6.5\n  alt_m: .nan\n", "origin.alt_m"},
      {"origin: [46, 6.5]\n", "origin"}};
  for (const auto& [yaml, where] : bad) {
    try {
      run_config_from(ConfigNode::parse(yaml, "mem.yaml"));
      ADD_FAILURE() << "accepted " << yaml;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
    }
  }
}

TEST(MapExporters, TextFromATrackNeverBreaksTheDocument) {
  GeodeticTrack t;
  t.name = "a<b>&\"c\" \x01 \xff\xfe end";  // markup, a control byte, invalid UTF-8
  t.footfalls = {{0, 0.0, {46.5, 6.5, 0.0}, 0.0, "pdr", "in\x02door"}, {1, 1.0, {46.5001, 6.5, 0.0}, 10.0, "pdr", ""}};
  for (const std::string& xml : {KmlTrackExporter().document({t}), GpxTrackExporter().document({t})}) {
    tinyxml2::XMLDocument doc;
    ASSERT_EQ(doc.Parse(xml.c_str(), xml.size()), tinyxml2::XML_SUCCESS) << xml;
    EXPECT_NE(xml.find("a&lt;b&gt;&amp;"), std::string::npos);
    EXPECT_EQ(xml.find('\x01'), std::string::npos);
  }
  const std::string json = GeoJsonTrackExporter().document({t});
  EXPECT_EQ(json.find('\xff'), std::string::npos);
  EXPECT_NE(json.find("a<b>&\\\"c\\\""), std::string::npos) << json;
  EXPECT_NE(json.find("[6.500000000,46.500100000,0.0000]"), std::string::npos) << json;
}

// RFC 7946 3.1.9: a track over the antimeridian is cut in two parts that meet at +-180 deg,
// not drawn as a line around the world; the footfall points stay as they are.
TEST(MapExporters, ATrackOverTheAntimeridianIsCutInTwoLines) {
  GeodeticTrack t;
  t.name = "taveuni";
  // Eastward over 180 deg at 16.8 S (Taveuni, Fiji), 1 m of latitude change per step.
  t.footfalls = {{0, 0.0, {-16.80000, 179.99998, 10.0}, 90.0, "pdr", ""},
                 {1, 1.0, {-16.80001, 179.99999, 10.0}, 90.0, "pdr", ""},
                 {2, 2.0, {-16.80002, -179.99999, 12.0}, 90.0, "pdr", ""},
                 {3, 3.0, {-16.80003, -179.99998, 12.0}, 90.0, "pdr", ""}};
  const std::string json = GeoJsonTrackExporter().document({t});
  EXPECT_NE(json.find("\"type\":\"MultiLineString\""), std::string::npos) << json;
  // The cut is half way between footfalls 1 and 2, in latitude and height too.
  EXPECT_NE(json.find("[179.999990000,-16.800010000,10.0000],[180.000000000,-16.800015000,11.0000]],"
                      "[[-180.000000000,-16.800015000,11.0000],[-179.999990000,-16.800020000,12.0000]"),
            std::string::npos)
      << json;
  EXPECT_NE(json.find("\"type\":\"Point\",\"coordinates\":[-179.999990000,-16.800020000,12.0000]"), std::string::npos);
  // Westward the other way round; a track that does not cross stays one LineString.
  std::reverse(t.footfalls.begin(), t.footfalls.end());
  const std::string west = GeoJsonTrackExporter().document({t});
  EXPECT_NE(west.find("[-180.000000000,-16.800015000,11.0000]],[[180.000000000,-16.800015000,11.0000]"),
            std::string::npos)
      << west;
  t.footfalls.resize(2);
  EXPECT_NE(GeoJsonTrackExporter().document({t}).find("\"type\":\"LineString\""), std::string::npos);
}

}  // namespace
}  // namespace pdrnav
