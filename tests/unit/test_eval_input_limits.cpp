// The eval readers on hostile input (issue 10): an implausible coordinate, an endless line,
// control bytes in a cell; each one InputError "FILE:LINE: what".
#include <gtest/gtest.h>

#include <string>

#include "input_error_expectations.hpp"
#include "pdrnav/common/error.hpp"
#include "pdrnav/eval/ground_truth.hpp"
#include "scratch_dir_test.hpp"

namespace {

using pdrnav::testing::expect_input_error;
using namespace pdrnav::eval;

class EvalInputLimits : public pdrnav::testing::ScratchDirTest {};

TEST_F(EvalInputLimits, ImplausibleGcpCoordinateIsAnError) {
  // 1e308 is finite, but any distance from it overflows: evaluate used to exit 0 with null.
  const auto big = write("big_GCP.csv", "stride_number,gcp_x_m,gcp_y_m\n0,0,0\n1,1e308,0\n");
  expect_input_error([&] { read_gcp_csv(big); }, big, 3,
                     "column 'gcp_x_m': '1e308' is not a plausible coordinate (|value| <= 1e7 m)");
  const auto neg = write("neg_GCP.csv", "stride_number,gcp_x_m,gcp_y_m\n0,0,-2e7\n");
  expect_input_error([&] { read_gcp_csv(neg); }, neg, 2, "column 'gcp_y_m': '-2e7' is not a plausible coordinate");
  // Large but real local coordinates (a UTM northing) still read.
  const auto utm = write("utm_GCP.csv", "stride_number,gcp_x_m,gcp_y_m\n0,391234.5,6465432.25\n");
  EXPECT_EQ(read_gcp_csv(utm).at(0).y, 6465432.25);
}

TEST_F(EvalInputLimits, OverlongLineIsAnErrorNotAnAllocation) {
  // A 1 GiB one-line file used to be read whole by getline (2-3 GB resident).
  const auto head = write("long_GCP.csv", std::string(100000, 'x') + "\n");
  expect_input_error([&] { read_gcp_csv(head); }, head, 1, "line longer than 65536 bytes");
  const auto row = write("row_GCP.csv", "stride_number,gcp_x_m,gcp_y_m\n0,0,0\n1,2," + std::string(70000, '3') + "\n");
  expect_input_error([&] { read_gcp_csv(row); }, row, 3, "line longer than 65536 bytes");
  // Without a final newline too.
  const auto last = write("last_GCP.csv", "stride_number,gcp_x_m,gcp_y_m\n" + std::string(70000, '1'));
  expect_input_error([&] { read_gcp_csv(last); }, last, 2, "line longer than 65536 bytes");
  // Just under the limit reads (and fails on content, not length).
  const auto fits = write("fits_GCP.csv", "stride_number,gcp_x_m,gcp_y_m\n0,0," + std::string(65000, '1') + "\n");
  expect_input_error([&] { read_gcp_csv(fits); }, fits, 2, "is out of range");
}

TEST_F(EvalInputLimits, ControlBytesAreEscapedInMessages) {
  const auto path = write("ctl_GCP.csv", "stride_number,gcp_x_m,gcp_y_m\n0,\x1b[31mred\x07,0\n");
  expect_input_error([&] { read_gcp_csv(path); }, path, 2, "column 'gcp_x_m': '\\x1b[31mred\\x07' is not a number");
  const auto dup = write("dup_GCP.csv", "a\x01,a\x01\n");
  expect_input_error([&] { read_gcp_csv(dup); }, dup, 1, "duplicate column 'a\\x01'");
}

}  // namespace
