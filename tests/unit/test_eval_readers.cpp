#include <gtest/gtest.h>

#include "input_error_expectations.hpp"
#include "scratch_dir_test.hpp"
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

#include "pdrnav/common/error.hpp"
#include "pdrnav/eval/ground_truth.hpp"
#include "pdrnav/eval/track_file.hpp"

using namespace pdrnav::eval;
using pdrnav::InputError;

namespace {

namespace fs = std::filesystem;

// A scratch directory per test, removed afterwards.
class EvalReaders : public pdrnav::testing::ScratchDirTest {
 protected:


};

using pdrnav::testing::expect_input_error;

}  // namespace

TEST_F(EvalReaders, TrackByColumnName) {
  // Columns in another order, extra columns, CRLF line ends, a blank line, spaces and a '+'.
  const auto path = write("track.csv",
                          "step, heading_deg ,z,y,x,t,quality\r\n"
                          "0,90.5,0.01,2,1,1.25,good\r\n"
                          "\r\n"
                          "1,+180,-0.02,4.5,3e-1,2.5,bad\r\n");
  const auto track = read_track_csv(path);
  ASSERT_EQ(track.size(), 2u);
  EXPECT_DOUBLE_EQ(track[0].t, 1.25);
  EXPECT_DOUBLE_EQ(track[0].x, 1.0);
  EXPECT_DOUBLE_EQ(track[0].y, 2.0);
  EXPECT_DOUBLE_EQ(track[0].z, 0.01);
  EXPECT_DOUBLE_EQ(track[0].heading_deg, 90.5);
  EXPECT_DOUBLE_EQ(track[1].x, 0.3);
  EXPECT_DOUBLE_EQ(track[1].heading_deg, 180.0);
}

TEST_F(EvalReaders, TrackWithHeaderOnlyIsEmpty) {
  EXPECT_TRUE(read_track_csv(write("t.csv", "t,x,y,z,heading_deg\n")).empty());
}

TEST_F(EvalReaders, TrackMissingColumn) {
  const auto path = write("t.csv", "t,x,y,z\n1,0,0,0\n");
  expect_input_error([&] { read_track_csv(path); }, path, 1, "missing column 'heading_deg'");
}

TEST_F(EvalReaders, TrackNonNumeric) {
  const auto path = write("t.csv", "t,x,y,z,heading_deg\n1,0,0,0,0\n2,0,abc,0,0\n");
  expect_input_error([&] { read_track_csv(path); }, path, 3, "column 'y': 'abc' is not a number");
}

TEST_F(EvalReaders, TrackTrailingGarbage) {
  const auto path = write("t.csv", "t,x,y,z,heading_deg\n1,0,0,0,12deg\n");
  expect_input_error([&] { read_track_csv(path); }, path, 2, "'12deg' is not a number");
}

TEST_F(EvalReaders, TrackNaNAndInfinity) {
  const auto nan = write("nan.csv", "t,x,y,z,heading_deg\n1,0,0,0,0\n2,0,0,0,0\n3,nan,0,0,0\n");
  expect_input_error([&] { read_track_csv(nan); }, nan, 4, "column 'x': 'nan' is not a finite");
  const auto inf = write("inf.csv", "t,x,y,z,heading_deg\n1,0,0,-inf,0\n");
  expect_input_error([&] { read_track_csv(inf); }, inf, 2, "column 'z': '-inf' is not a finite");
  const auto big = write("big.csv", "t,x,y,z,heading_deg\n1,0,1e999,0,0\n");
  expect_input_error([&] { read_track_csv(big); }, big, 2, "out of range");
}

TEST_F(EvalReaders, TrackEmptyCell) {
  const auto path = write("t.csv", "t,x,y,z,heading_deg\n1,,0,0,0\n");
  expect_input_error([&] { read_track_csv(path); }, path, 2, "column 'x': empty cell");
}

TEST_F(EvalReaders, TrackWrongFieldCount) {
  const auto path = write("t.csv", "t,x,y,z,heading_deg\n1,0,0,0,0\n\n2,0,0,0\n");
  expect_input_error([&] { read_track_csv(path); }, path, 4, "4 fields, the header has 5");
}

TEST_F(EvalReaders, TrackTimeMustIncrease) {
  const auto path = write("t.csv", "t,x,y,z,heading_deg\n1,0,0,0,0\n2,0,0,0,0\n2,1,0,0,0\n");
  expect_input_error([&] { read_track_csv(path); }, path, 4, "time does not increase");
}

TEST_F(EvalReaders, TrackDuplicateColumn) {
  const auto path = write("t.csv", "t,x,y,z,x,heading_deg\n");
  expect_input_error([&] { read_track_csv(path); }, path, 1, "duplicate column 'x'");
}

TEST_F(EvalReaders, MissingOrEmptyFile) {
  const auto missing = (dir_ / "nope.csv").string();
  expect_input_error([&] { read_track_csv(missing); }, missing, 0, "cannot open file");
  const auto empty = write("empty.csv", "");
  expect_input_error([&] { read_track_csv(empty); }, empty, 0, "empty file");
}

TEST_F(EvalReaders, GcpFile) {
  const auto path =
      write("w_GCP.csv", "stride_number,gcp_x_m,gcp_y_m\n0,0.0000,-0.0000\n1,0.652,0.018\n");
  const auto gcp = read_gcp_csv(path);
  ASSERT_EQ(gcp.size(), 2u);
  EXPECT_EQ(gcp[1].stride, 1);
  EXPECT_DOUBLE_EQ(gcp[1].x, 0.652);
  EXPECT_DOUBLE_EQ(gcp[1].y, 0.018);
}

TEST_F(EvalReaders, GcpBadInput) {
  const auto missing = write("a_GCP.csv", "stride_number,gcp_x_m\n0,0\n");
  expect_input_error([&] { read_gcp_csv(missing); }, missing, 1, "missing column 'gcp_y_m'");
  const auto text = write("b_GCP.csv", "stride_number,gcp_x_m,gcp_y_m\n0,0,0\n1,one,0\n");
  expect_input_error([&] { read_gcp_csv(text); }, text, 3,
                     "column 'gcp_x_m': 'one' is not a number");
  const auto nan = write("c_GCP.csv", "stride_number,gcp_x_m,gcp_y_m\n0,0,0\n1,0,0\n2,0,NaN\n");
  expect_input_error([&] { read_gcp_csv(nan); }, nan, 4, "column 'gcp_y_m': 'NaN' is not a finite");
  const auto frac = write("d_GCP.csv", "stride_number,gcp_x_m,gcp_y_m\n0,0,0\n1.5,0,0\n");
  expect_input_error([&] { read_gcp_csv(frac); }, frac, 3, "'1.5' is not an integer");
  const auto order = write("e_GCP.csv", "stride_number,gcp_x_m,gcp_y_m\n0,0,0\n2,0,0\n2,1,0\n");
  expect_input_error([&] { read_gcp_csv(order); }, order, 4, "stride number does not increase");
  const auto none = write("f_GCP.csv", "stride_number,gcp_x_m,gcp_y_m\n");
  expect_input_error([&] { read_gcp_csv(none); }, none, 0, "no ground-control points");
}

TEST_F(EvalReaders, StrideTimesFile) {
  // The LORD files write every number in scientific notation; the gcp columns are ignored.
  const auto path = write("s.csv",
                          "strideIndex,timestamp,gcpX,gcpY\n"
                          "4.270000000000000000e+02,2.134995221999999693e+00,0,0\n"
                          "6.150000000000000000e+02,3.074974774999999827e+00,junk,junk\n");
  const auto s = read_stride_times_csv(path);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].sample_index, 427);
  EXPECT_EQ(s[1].sample_index, 615);
  EXPECT_DOUBLE_EQ(s[1].t, 3.074974774999999827);
}

TEST_F(EvalReaders, StrideTimesBadInput) {
  const auto missing = write("a.csv", "strideIndex,time\n1,1\n");
  expect_input_error([&] { read_stride_times_csv(missing); }, missing, 1,
                     "missing column 'timestamp'");
  const auto nan = write("b.csv", "strideIndex,timestamp\n1,1\n2,nan\n");
  expect_input_error([&] { read_stride_times_csv(nan); }, nan, 3, "column 'timestamp': 'nan'");
  const auto back = write("c.csv", "strideIndex,timestamp\n1,1\n2,2\n3,1.5\n");
  expect_input_error([&] { read_stride_times_csv(back); }, back, 4, "time does not increase");
  const auto index = write("d.csv", "strideIndex,timestamp\n5,1\n4,2\n");
  expect_input_error([&] { read_stride_times_csv(index); }, index, 3,
                     "sample index does not increase");
}

TEST_F(EvalReaders, GroundTruthPairsRowsAndChecksCounts) {
  const auto gcp =
      write("w_GCP.csv", "stride_number,gcp_x_m,gcp_y_m\n0,0,0\n1,0.5,0\n2,1.5,0.25\n");
  const auto times3 =
      write("w_strideIndex_timestamp_gcpX_gcpY.csv",
            "strideIndex,timestamp,gcpX,gcpY\n10,0.5,0,0\n20,1.5,0,0\n30,2.5,0,0\n");
  const auto truth = read_gcp_ground_truth(gcp, times3);
  ASSERT_EQ(truth.size(), 3u);
  EXPECT_EQ(truth[2].stride, 2);
  EXPECT_DOUBLE_EQ(truth[2].t, 2.5);
  EXPECT_DOUBLE_EQ(truth[2].x, 1.5);
  EXPECT_DOUBLE_EQ(truth[2].y, 0.25);
  EXPECT_DOUBLE_EQ(gcp_path_length(truth), 0.5 + std::hypot(1.0, 0.25));

  const auto times2 = write("two.csv", "strideIndex,timestamp\n10,0.5\n20,1.5\n");
  expect_input_error([&] { read_gcp_ground_truth(gcp, times2); }, times2, 0,
                     "2 strides, but " + gcp + " has 3");
}

TEST_F(EvalReaders, StrideTimesPathIsDerivedFromTheGcpName) {
  const auto gcp = write("SensorConnectData_07_GCP.csv", "");
  EXPECT_EQ(resolve_stride_times_path(gcp, "/explicit.csv"), "/explicit.csv");
  EXPECT_THROW(resolve_stride_times_path(gcp), std::runtime_error);  // derived file absent
  const auto strides = write("SensorConnectData_07_strideIndex_timestamp_gcpX_gcpY.csv", "");
  EXPECT_EQ(resolve_stride_times_path(gcp), strides);
  EXPECT_THROW(resolve_stride_times_path(write("truth.csv", "")), std::runtime_error);
}
