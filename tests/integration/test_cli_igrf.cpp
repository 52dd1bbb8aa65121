// `pdrnav igrf`: the published Perth reference through the CLI (JSON and table), and one-line
// errors for a date outside the model and a bad coefficient file.
#include <gtest/gtest.h>

#include "cli_runner.hpp"
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

namespace {

using pdrnav::testing::CliRun;
using pdrnav::testing::json_number;
using pdrnav::testing::run_cli;

const std::string kCoeffs = std::string(" --coeffs '") + PDRNAV_CONFIG_DIR + "/geo/igrf14coeffs.txt'";

TEST(CliIgrf, PerthJson) {
  const CliRun r = run_cli("igrf --lat -31.9398 --lon 115.9665 --alt-m 0 --date 2025-08-16 --json" + kCoeffs);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NEAR(json_number(r.output, "declination_deg"), -1.49, 0.005) << r.output;
  EXPECT_NEAR(json_number(r.output, "inclination_deg"), -65.82, 0.005) << r.output;
  EXPECT_NEAR(json_number(r.output, "horizontal_nT"), 23943.1, 0.05) << r.output;
  EXPECT_NEAR(json_number(r.output, "total_nT"), 58455.2, 0.05) << r.output;
  for (const char* key : {"north_nT", "east_nT", "down_nT"}) EXPECT_TRUE(std::isfinite(json_number(r.output, key))) << key;
}

TEST(CliIgrf, PerthTable) {
  const CliRun r = run_cli("igrf --lat -31.9398 --lon 115.9665 --year 2025.6219" + kCoeffs);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("declination D       -1.49 deg"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("total F           58455.2 nT"), std::string::npos) << r.output;
}

TEST(CliIgrf, DateOutsideTheModelIsOneLineError) {
  const CliRun r = run_cli("igrf --lat 0 --lon 0 --year 2031" + kCoeffs);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.output, "pdrnav: error: date 2031.000 is outside the IGRF model's span 1900.000 to 2030.000\n");
}

TEST(CliIgrf, BadCoefficientFileNamesFileAndLine) {
  // A test-value table is not a coefficient table: the error must say where.
  const std::string bad = std::string(PDRNAV_TEST_DATA_DIR) + "/igrf/igrf14_test_values_bgs_pyIGRF.csv";
  const CliRun r = run_cli("igrf --lat 0 --lon 0 --year 2020 --coeffs '" + bad + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.output, "pdrnav: error: " + bad + ":3: unexpected line (not a comment, header or g/h row)\n");
}

TEST(CliIgrf, NeedsExactlyOneDate) {
  // Usage errors exit 2 (runtime errors 1).
  EXPECT_EQ(run_cli("igrf --lat 0 --lon 0" + kCoeffs).status, 2);
  EXPECT_EQ(run_cli("igrf --lat 0 --lon 0 --year 2020 --date 2020-01-01" + kCoeffs).status, 2);
  EXPECT_EQ(run_cli("igrf --lat 0 --lon 0 --year 2020 --alt-km 1" + kCoeffs).status, 2);
}

}  // namespace
