// IGRF-14: the shipped coefficient table against published test values (the original Fortran
// igrf14syn and BGS pyIGRF, geocentric), a published geodetic reference (Perth), the parser's
// error messages, the date span and the date helpers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pdrnav/common/error.hpp"
#include "pdrnav/geo/igrf_model.hpp"

namespace pdrnav::geo {
namespace {

const std::string kCoeffs = std::string(PDRNAV_CONFIG_DIR) + "/geo/igrf14coeffs.txt";
const std::string kData = std::string(PDRNAV_TEST_DATA_DIR) + "/igrf/";
constexpr double kToleranceNt = 0.3;  // upstream tolerance of the Fortran test values

const IgrfModel& model() {
  static const IgrfModel m = IgrfModel::load(kCoeffs);
  return m;
}

TEST(IgrfModel, ShippedTableLoads) {
  EXPECT_EQ(model().max_degree(), 13);
  EXPECT_DOUBLE_EQ(model().first_year(), 1900.0);
  EXPECT_DOUBLE_EQ(model().last_year(), 2030.0);
  // igrf14syn: degree 10 before 1995; 1995-2000 interpolates toward the degree-13 2000 model.
  EXPECT_EQ(model().degree_at(1900.0), 10);
  EXPECT_EQ(model().degree_at(1994.9), 10);
  EXPECT_EQ(model().degree_at(1995.0), 13);
  EXPECT_EQ(model().degree_at(2000.0), 13);
  EXPECT_EQ(model().degree_at(2027.0), 13);
}

// 88 of the rows are dated 2030-2035, which igrf14syn extrapolates (with a warning): they are
// checked through extrapolated_to(2035), and the default model must reject them.
TEST(IgrfModel, MatchesFortranTestValues) {
  std::ifstream in(kData + "IGRF14_test_geocentric.txt");
  ASSERT_TRUE(in) << "missing test data";
  const IgrfModel to_2035 = model().extrapolated_to(2035.0);
  double date = 0, r = 0, colat = 0, elon = 0, x = 0, y = 0, z = 0, f = 0;
  std::size_t rows = 0;
  std::size_t extrapolated = 0;
  double max_err = 0;
  double max_err_in_span = 0;
  bool saw_pole = false;
  while (in >> date >> r >> colat >> elon >> x >> y >> z >> f) {
    ++rows;
    const bool in_span = date <= model().last_year();
    if (!in_span) {
      ++extrapolated;
      EXPECT_THROW(model().field_geocentric(r, colat, elon, date), std::out_of_range);
    }
    const auto b = to_2035.field_geocentric(r, colat, elon, date);
    const double err = std::max({std::abs(b.north_nT - x), std::abs(b.east_nT - y), std::abs(b.down_nT - z),
                                 std::abs(b.total_nT - f)});
    max_err = std::max(max_err, err);
    if (in_span) max_err_in_span = std::max(max_err_in_span, err);
    EXPECT_LE(err, kToleranceNt) << "row " << rows << ": " << date << " " << r << " " << colat << " " << elon;
    if (colat == 0.0) {
      saw_pole = true;
      EXPECT_TRUE(std::isfinite(b.east_nT));
    }
  }
  EXPECT_EQ(rows, 2000u);
  EXPECT_EQ(extrapolated, 88u);
  EXPECT_TRUE(saw_pole) << "the pole row is the point of this test";
  RecordProperty("max_error_nT", std::to_string(max_err));
  std::cout << "[ igrf ] 2000 Fortran rows: max |error| " << max_err << " nT (" << max_err_in_span
            << " nT over the " << rows - extrapolated << " rows up to 2030)\n";
}

TEST(IgrfModel, MatchesBgsPyIgrfTestValues) {
  std::ifstream in(kData + "igrf14_test_values_bgs_pyIGRF.csv");
  ASSERT_TRUE(in) << "missing test data";
  std::string line;
  std::size_t rows = 0;
  double max_err = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("date", 0) == 0) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    double date = 0, colat = 0, elon = 0, r = 0, x = 0, y = 0, z = 0;
    ASSERT_TRUE(ss >> date >> colat >> elon >> r >> x >> y >> z) << line;
    ++rows;
    const auto b = model().field_geocentric(r, colat, elon, date);
    const double err = std::max({std::abs(b.north_nT - x), std::abs(b.east_nT - y), std::abs(b.down_nT - z)});
    max_err = std::max(max_err, err);
    EXPECT_LE(err, kToleranceNt) << line;
  }
  EXPECT_EQ(rows, 12u);
  RecordProperty("max_error_nT", std::to_string(max_err));
  std::cout << "[ igrf ] 12 BGS points: max |error| " << max_err << " nT\n";
}

// The pole's east component is the limit along the meridian: approaching the pole along that
// meridian must converge to it (no 1/sin(colat) blow-up and no arbitrary longitude).
TEST(IgrfModel, PoleIsTheLimitAlongTheMeridian) {
  const auto at = model().field_geocentric(7142.45, 0.0, 236.90, 1935.1);
  const auto near = model().field_geocentric(7142.45, 1e-7, 236.90, 1935.1);
  EXPECT_NEAR(at.north_nT, near.north_nT, 1e-3);
  EXPECT_NEAR(at.east_nT, near.east_nT, 1e-3);
  EXPECT_NEAR(at.down_nT, near.down_nT, 1e-3);
  EXPECT_NEAR(at.north_nT, -2119.86970, kToleranceNt);
  EXPECT_NEAR(at.east_nT, 178.76158, kToleranceNt);
}

// Published: Perth (-31.9398, 115.9665, h = 0), IGRF-14, 2025-08-16:
// D = -1.49 deg, I = -65.82 deg, H = 23943.1 nT, F = 58455.2 nT. Must round to those digits.
TEST(IgrfModel, PerthGeodeticReference) {
  const double year = decimal_year(2025, 8, 16);
  const auto b = model().field_geodetic(-31.9398, 115.9665, 0.0, year);
  EXPECT_LE(std::abs(b.declination_deg - -1.49), 0.005) << b.declination_deg;
  EXPECT_LE(std::abs(b.inclination_deg - -65.82), 0.005) << b.inclination_deg;
  EXPECT_LE(std::abs(b.horizontal_nT - 23943.1), 0.05) << b.horizontal_nT;
  EXPECT_LE(std::abs(b.total_nT - 58455.2), 0.05) << b.total_nT;
  std::cout << "[ igrf ] Perth: D " << b.declination_deg << " deg, I " << b.inclination_deg << " deg, H "
            << b.horizontal_nT << " nT, F " << b.total_nT << " nT\n";
}

// Geodetic and geocentric evaluations agree where the frames coincide (equator, poles in F).
TEST(IgrfModel, GeodeticAndGeocentricAgreeOnTheEquator) {
  const double a_km = 6378.137;
  const auto gd = model().field_geodetic(0.0, 30.0, 0.0, 2020.0);
  const auto gc = model().field_geocentric(a_km, 90.0, 30.0, 2020.0);
  EXPECT_NEAR(gd.north_nT, gc.north_nT, 1e-6);
  EXPECT_NEAR(gd.east_nT, gc.east_nT, 1e-6);
  EXPECT_NEAR(gd.down_nT, gc.down_nT, 1e-6);
}

TEST(IgrfModel, RejectsDatesOutsideTheModel) {
  EXPECT_NO_THROW(model().field_geodetic(0, 0, 0, 1900.0));
  EXPECT_NO_THROW(model().field_geodetic(0, 0, 0, 2030.0));
  for (double bad : {1899.999, 2030.001, 2100.0, std::nan("")}) {
    try {
      model().field_geodetic(0, 0, 0, bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const std::out_of_range& e) {
      EXPECT_NE(std::string(e.what()).find("outside the IGRF model's span 1900.000 to 2030.000"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(model().field_geocentric(6371.2, 0, 0, 1899.0), std::out_of_range);
  EXPECT_THROW(model().extrapolated_to(2029.0), std::invalid_argument);
  EXPECT_THROW(model().extrapolated_to(2035.0).field_geodetic(0, 0, 0, 2035.1), std::out_of_range);
  EXPECT_THROW(model().field_geodetic(90.5, 0, 0, 2020.0), std::out_of_range);
  EXPECT_THROW(model().field_geocentric(0.0, 10, 0, 2020.0), std::out_of_range);
}

// --- parser errors -------------------------------------------------------------------------

const std::string kHeader =
    "# a comment\n"
    "c/s deg ord IGRF IGRF SV\n"
    "g/h n m 2000.0 2005.0 2005-10\n";
const std::string kRows =
    "g  1  0 -29619.4 -29554.63 11.4\n"
    "g  1  1  -1728.2  -1669.05 16.7\n"
    "h  1  1   5186.1   5077.99 -28.8\n";

std::string error_of(const std::string& text) {
  std::istringstream in(text);
  try {
    IgrfModel::read(in, "c.txt");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(IgrfModelParser, MinimalTableLoads) {
  std::istringstream in(kHeader + kRows);
  const auto m = IgrfModel::read(in, "c.txt");
  EXPECT_EQ(m.max_degree(), 1);
  EXPECT_DOUBLE_EQ(m.last_year(), 2010.0);
  // On the equator at r = a and lon 0 only g10 contributes to X: X = -g10.
  const auto b = m.field_geocentric(IgrfModel::kReferenceRadiusKm, 90.0, 0.0, 2000.0);
  EXPECT_NEAR(b.north_nT, 29619.4, 1e-6);
}

TEST(IgrfModelParser, BadContentNamesFileAndLine) {
  EXPECT_EQ(error_of(kHeader + "g  1  0 -29619.4 abc 11.4\n"), "c.txt:4: bad number 'abc' in field 5");
  EXPECT_EQ(error_of(kHeader + "g  1  0 -29619.4 11.4\n"),
            "c.txt:4: expected 6 fields (g/h, n, m, 2 epochs, SV), got 5");
  EXPECT_EQ(error_of(kHeader + "h  1  0 1 2 3\n"), "c.txt:4: h coefficient with m = 0");
  EXPECT_EQ(error_of(kHeader + "g  1  2 1 2 3\n"), "c.txt:4: bad order m '2' for degree 1");
  EXPECT_EQ(error_of(kHeader + "g  0  0 1 2 3\n"), "c.txt:4: bad degree n '0'");
  EXPECT_EQ(error_of(kHeader + kRows + "g  1  1 1 2 3\n"), "c.txt:7: duplicate coefficient g 1 1");
  EXPECT_EQ(error_of(kHeader + "g  1  0 1 2 3\n"), "c.txt: missing coefficient g 1 1");
  EXPECT_EQ(error_of(kRows), "c.txt:1: coefficient row before the 'g/h n m' header line");
  EXPECT_EQ(error_of("g/h n m 2005.0 2000.0 2000-05\n"), "c.txt:1: epoch 2000.0 does not follow 2005.000");
  EXPECT_EQ(error_of("g/h n m 2000.0 2005.0 SV\n"),
            "c.txt:1: bad secular-variation span 'SV' (expected e.g. 2025-30)");
  EXPECT_EQ(error_of("g/h n m 2000.0 2005.0 2000-05\n"),
            "c.txt:1: secular variation starts at 2000.000, not at the last epoch 2005.000");
  EXPECT_EQ(error_of(kHeader + "x 1 0 1 2 3\n"), "c.txt:4: unexpected line (not a comment, header or g/h row)");
  EXPECT_EQ(error_of("# only comments\n"), "c.txt: no 'g/h n m <epochs> <SV span>' header line");
  EXPECT_EQ(error_of(kHeader), "c.txt: no coefficient rows");
}

TEST(IgrfModelParser, MissingFileIsAnInputError) {
  EXPECT_THROW(IgrfModel::load(kData + "no-such-file.txt"), InputError);
}

// --- lookup and dates ------------------------------------------------------------------------

TEST(IgrfLocator, FindsTheShippedTable) {
  const std::string path = locate_igrf_coefficients();
  EXPECT_NE(path.find("geo/igrf14coeffs.txt"), std::string::npos) << path;
  EXPECT_EQ(locate_igrf_coefficients(kCoeffs), kCoeffs);
  EXPECT_THROW(locate_igrf_coefficients(kData + "no-such-file.txt"), ConfigError);
}

TEST(DecimalYear, StartOfDayOverDaysInYear) {
  EXPECT_DOUBLE_EQ(decimal_year(2025, 1, 1), 2025.0);
  EXPECT_DOUBLE_EQ(decimal_year(2025, 8, 16), 2025.0 + 227.0 / 365.0);
  EXPECT_DOUBLE_EQ(decimal_year(2024, 12, 31), 2024.0 + 365.0 / 366.0);
  EXPECT_DOUBLE_EQ(decimal_year_from_iso_date("2024-03-01"), 2024.0 + 60.0 / 366.0);
  EXPECT_THROW(decimal_year(2025, 2, 29), std::invalid_argument);
  EXPECT_THROW(decimal_year(2025, 13, 1), std::invalid_argument);
  EXPECT_THROW(decimal_year_from_iso_date("2025-8-16"), std::invalid_argument);
  EXPECT_THROW(decimal_year_from_iso_date("2025-08-1x"), std::invalid_argument);
}

}  // namespace
}  // namespace pdrnav::geo
