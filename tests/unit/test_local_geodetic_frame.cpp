// LocalGeodeticFrame: ENU <-> WGS84 checked against the textbook geodetic -> ECEF -> ENU
// formulas written out here (independent of GeographicLib), plus round trips and the
// "LAT,LON[,ALT_M]" parser's range checks.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <tuple>

#include "pdrnav/geo/local_geodetic_frame.hpp"

namespace pdrnav::geo {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kA = 6378137.0;                 // WGS84 semi-major axis, m
constexpr double kF = 1.0 / 298.257223563;       // flattening
constexpr double kE2 = kF * (2.0 - kF);          // first eccentricity squared

Eigen::Vector3d ecef(const GeodeticPoint& p) {
  const double lat = p.lat_deg * kDeg, lon = p.lon_deg * kDeg;
  const double n = kA / std::sqrt(1.0 - kE2 * std::sin(lat) * std::sin(lat));
  return {(n + p.alt_m) * std::cos(lat) * std::cos(lon), (n + p.alt_m) * std::cos(lat) * std::sin(lon),
          (n * (1.0 - kE2) + p.alt_m) * std::sin(lat)};
}

Eigen::Vector3d textbook_enu(const GeodeticPoint& origin, const GeodeticPoint& p) {
  const double lat = origin.lat_deg * kDeg, lon = origin.lon_deg * kDeg;
  const Eigen::Vector3d d = ecef(p) - ecef(origin);
  const Eigen::Vector3d east(-std::sin(lon), std::cos(lon), 0.0);
  const Eigen::Vector3d north(-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat));
  const Eigen::Vector3d up(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
  return {east.dot(d), north.dot(d), up.dot(d)};
}

TEST(LocalGeodeticFrame, MatchesTheTextbookEnuFormulas) {
  for (const GeodeticPoint& origin : {GeodeticPoint{46.5191, 6.5668, 380.0}, GeodeticPoint{-33.8568, 151.2153, 5.0},
                                     GeodeticPoint{0.0, -179.99, 0.0}, GeodeticPoint{78.2232, 15.6267, 30.0}}) {
    const LocalGeodeticFrame frame(origin);
    // Points a walk can reach: up to ~2 km away, a few floors up or down.
    for (const auto& [dlat, dlon, dalt] : {std::tuple{0.01, 0.0, 0.0}, {0.0, 0.02, 0.0}, {-0.013, 0.007, 12.5},
                                           {0.0001, -0.0002, -3.0}}) {
      GeodeticPoint p{origin.lat_deg + dlat, origin.lon_deg + dlon, origin.alt_m + dalt};
      if (p.lon_deg < -180.0) p.lon_deg += 360.0;
      const Eigen::Vector3d expected = textbook_enu(origin, p);
      const Eigen::Vector3d enu = frame.to_enu(p);
      EXPECT_LT((enu - expected).norm(), 1e-6) << origin.lat_deg << "," << origin.lon_deg << ": " << enu.transpose()
                                               << " vs " << expected.transpose();
    }
  }
}

TEST(LocalGeodeticFrame, OriginIsZeroAndRoundTripsStayWithinAMicrometre) {
  const GeodeticPoint origin{46.5191, 6.5668, 380.0};
  const LocalGeodeticFrame frame(origin);
  const GeodeticPoint o = frame.to_geodetic(Eigen::Vector3d::Zero());
  EXPECT_NEAR(o.lat_deg, origin.lat_deg, 1e-12);
  EXPECT_NEAR(o.lon_deg, origin.lon_deg, 1e-12);
  EXPECT_NEAR(o.alt_m, origin.alt_m, 1e-9);
  for (const Eigen::Vector3d& enu : {Eigen::Vector3d(123.4, -56.7, 1.2), Eigen::Vector3d(-2000.0, 1500.0, -30.0),
                                    Eigen::Vector3d(0.0005, 0.0, 0.0)}) {
    const Eigen::Vector3d back = frame.to_enu(frame.to_geodetic(enu));
    EXPECT_LT((back - enu).norm(), 1e-6) << enu.transpose();
  }
  // 1 km north at 46.5 deg, 380 m up, is 1 km / (M + h) rad of latitude (M = meridian radius
  // of curvature; the tangent plane leaves the ellipsoid by only 8 cm over that km).
  const double s = std::sin(origin.lat_deg * kDeg);
  const double m = kA * (1.0 - kE2) / std::pow(1.0 - kE2 * s * s, 1.5);
  const GeodeticPoint north = frame.to_geodetic(Eigen::Vector3d(0.0, 1000.0, 0.0));
  EXPECT_NEAR((north.lat_deg - origin.lat_deg) * kDeg * (m + origin.alt_m), 1000.0, 1e-3);
  EXPECT_NEAR(north.lon_deg, origin.lon_deg, 1e-12);
}

TEST(GeodeticPoint, ParsesLatLonAndOptionalAltitude) {
  const GeodeticPoint a = parse_geodetic_point("46.5191,6.5668");
  EXPECT_DOUBLE_EQ(a.lat_deg, 46.5191);
  EXPECT_DOUBLE_EQ(a.lon_deg, 6.5668);
  EXPECT_DOUBLE_EQ(a.alt_m, 0.0);
  const GeodeticPoint b = parse_geodetic_point("-33.8568,151.2153,-12.5");
  EXPECT_DOUBLE_EQ(b.lat_deg, -33.8568);
  EXPECT_DOUBLE_EQ(b.alt_m, -12.5);
  EXPECT_NO_THROW(parse_geodetic_point("90,180"));
  EXPECT_NO_THROW(parse_geodetic_point("-90,-180"));
}

TEST(GeodeticPoint, RejectsWhatIsNoPlaceOnEarth) {
  for (const char* bad : {"90.0001,0", "0,180.5", "0,-181", "0,0,nan", "0,0,inf", "1,2,3,4", "46.5", "", "a,b",
                          "46.5,", ",6.5", "46.5 ,6.5", "nan,0"}) {
    EXPECT_THROW(parse_geodetic_point(bad), std::invalid_argument) << bad;
  }
  try {
    parse_geodetic_point("91,0");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("latitude"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LocalGeodeticFrame(GeodeticPoint{0.0, 200.0, 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace pdrnav::geo
