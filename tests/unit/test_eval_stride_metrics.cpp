// Per-stride figures (eval/stride_metrics.hpp): stride-length ratio, similarity scale and the
// heading error of each stride, on tracks whose fault is known exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "pdrnav/eval/stride_metrics.hpp"
#include "pdrnav/common/error.hpp"

using namespace pdrnav::eval;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// An L-shaped walk of 1.2-m strides: 10 east, then 8 north. The track is the truth scaled
// by `scale` and turned by `turn_deg` counter-clockwise (ENU) about the start.
std::vector<StridePoint> walk(double scale, double turn_deg) {
  std::vector<StridePoint> pts;
  double x = 0.0, y = 0.0, path = 0.0;
  const double c = std::cos(turn_deg * kDeg), s = std::sin(turn_deg * kDeg);
  for (int i = 0; i <= 18; ++i) {
    if (i > 0) {
      (i <= 10 ? x : y) += 1.2;
      path += 1.2;
    }
    StridePoint p;
    p.t = 1.1 * i;
    p.truth_x = x;
    p.truth_y = y;
    p.track_x = scale * (c * x - s * y);
    p.track_y = scale * (s * x + c * y);
    p.path_m = path;
    pts.push_back(p);
  }
  return pts;
}

}  // namespace

TEST(StrideMetrics, ShortStridesShowAsTheirRatioAndScale) {
  const StrideMetrics m = stride_metrics(walk(0.975, 0.0));
  EXPECT_EQ(m.strides, 18u);
  EXPECT_EQ(m.ratio_strides, 18u);
  EXPECT_NEAR(m.stride_ratio_median, 0.975, 1e-12);
  EXPECT_NEAR(m.similarity_scale, 0.975, 1e-12);
  EXPECT_NEAR(m.heading_rms_deg, 0.0, 1e-9);
  EXPECT_NEAR(m.rows.back().error_m, 0.025 * std::hypot(12.0, 9.6), 1e-9);
  EXPECT_NEAR(m.rows.back().distance_m, 21.6, 1e-12);
}

TEST(StrideMetrics, HeadingErrorIsInCompassSense) {
  // Turned 5 deg counter-clockwise: every step points 5 deg anticlockwise of the truth's,
  // which a compass reads as -5 deg (docs/conventions.md). Length and scale are untouched.
  const StrideMetrics m = stride_metrics(walk(1.0, 5.0));
  for (const auto& r : m.rows) EXPECT_NEAR(r.heading_error_deg, -5.0, 1e-9) << r.t;
  EXPECT_NEAR(m.heading_mean_deg, -5.0, 1e-9);
  EXPECT_NEAR(m.heading_rms_deg, 5.0, 1e-9);
  EXPECT_NEAR(m.heading_max_deg, 5.0, 1e-9);
  EXPECT_NEAR(m.stride_ratio_median, 1.0, 1e-12);
  EXPECT_NEAR(m.similarity_scale, 1.0, 1e-12);
}

TEST(StrideMetrics, OneBentStrideIsSeenOnlyThere) {
  // The 13th point is placed 0.5 m off to the west: two strides bend, the rest are exact.
  auto pts = walk(1.0, 0.0);
  pts[13].track_x -= 0.5;
  const StrideMetrics m = stride_metrics(pts);
  int bent = 0;
  for (const auto& r : m.rows) bent += std::abs(r.heading_error_deg) > 1e-6;
  EXPECT_EQ(bent, 2);
  // The stride into it turns anticlockwise (west of north), the one out of it clockwise.
  EXPECT_NEAR(m.rows[12].heading_error_deg, -std::atan2(0.5, 1.2) / kDeg, 1e-9);
  EXPECT_NEAR(m.rows[13].heading_error_deg, std::atan2(0.5, 1.2) / kDeg, 1e-9);
  EXPECT_NEAR(m.rows[12].error_m, 0.5, 1e-12);
}

TEST(StrideMetrics, MissedPointsAndShortStridesAreNotScored) {
  auto pts = walk(1.0, 0.0);
  pts[5].valid = false;  // a stride the track missed: the strides into and out of it go
  pts[9].truth_x = pts[8].truth_x + 0.1;  // a 0.1-m truth step has no direction worth scoring
  pts[9].track_x = pts[9].truth_x;
  const StrideMetrics m = stride_metrics(pts);
  EXPECT_EQ(m.strides, 16u);
  EXPECT_EQ(m.ratio_strides, 15u);
  EXPECT_TRUE(std::isnan(m.rows[6].heading_error_deg));  // the row ending at point 9 (rows 1-4, 7-18)
  EXPECT_NEAR(m.rows[6].t, pts[9].t, 1e-12);
  const StrideMetrics none = stride_metrics({});
  EXPECT_EQ(none.strides, 0u);
  EXPECT_TRUE(std::isnan(none.stride_ratio_median));
  EXPECT_TRUE(std::isnan(none.similarity_scale));
}

TEST(StrideMetrics, CsvHasOneRowPerStrideAndNamesAnUnwritablePath) {
  auto pts = walk(1.0, 5.0);
  pts[9].truth_x = pts[8].truth_x + 0.1;
  const std::string path = ::testing::TempDir() + "/pdrnav_strides.csv";
  write_stride_csv(path, stride_metrics(pts));
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,distance_m,error_m,stride_m,truth_stride_m,heading_error_deg");
  int rows = 0, empty_heading = 0;
  while (std::getline(in, line)) {
    ++rows;
    empty_heading += line.back() == ',';
  }
  EXPECT_EQ(rows, 18);
  EXPECT_EQ(empty_heading, 1);
  std::remove(path.c_str());
  try {
    write_stride_csv("/nonexistent-dir/strides.csv", stride_metrics(pts));
    FAIL() << "no error";
  } catch (const pdrnav::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/strides.csv"), std::string::npos) << e.what();
  }
}
