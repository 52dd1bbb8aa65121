// The built-in classifier's rules (plugins/environment, docs/contexts.md) on synthetic
// strides with a known environment: a clean field says outdoor, a disturbed one with corners
// indoor, a disturbed one straight for the path window tunnel, no reference unknown; a
// 300 m radius bend stays a tunnel, a rest correction is no corner.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "pdrnav/environment/environment_classifier.hpp"

namespace pdrnav::environment {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Walker {
  EnvironmentClassifier c;
  double heading_rad = 0.0;
  std::string context = "unknown";
  bool on_grid = false;  // a grid-mode HDE snapping the current leg
  Proposal last;

  // One 1.4-m stride in the current heading; field error and dip error as given (nullopt:
  // no reference).
  Proposal stride(std::optional<double> field_pct, std::optional<double> dip_deg, double turn_deg = 0.0,
                  double rest_deg = 0.0) {
    heading_rad += turn_deg * kDeg;
    StrideEvidence e;
    // The PDR frame is turned by the rest correction; the walker is not.
    e.step_east_m = 1.4 * std::sin(heading_rad + rest_total_ + rest_deg * kDeg);
    e.step_north_m = 1.4 * std::cos(heading_rad + rest_total_ + rest_deg * kDeg);
    rest_total_ += rest_deg * kDeg;
    e.rest_heading_correction_rad = rest_deg * kDeg;
    e.field_error_pct = field_pct;
    e.dip_error_deg = dip_deg;
    e.current_context = context;
    e.on_building_grid = on_grid;
    last = c.update(e);
    return last;
  }
  double rest_total_ = 0.0;
};

TEST(EnvironmentClassifier, CleanFieldIsOutdoorAfterTheShortWindowFromUnknown) {
  Walker w;
  for (int i = 0; i < 9; ++i) EXPECT_EQ(w.stride(0.3, 0.2).context, "") << i;
  EXPECT_EQ(w.stride(0.3, 0.2).context, "outdoor");
  EXPECT_DOUBLE_EQ(w.last.confidence, 1.0);
}

TEST(EnvironmentClassifier, AFewDisturbedStridesOutdoorsChangeNothing) {
  Walker w;
  w.context = "outdoor";
  for (int i = 0; i < 30; ++i) w.stride(0.2, 0.1);
  // A manhole cover: 3 strides far off.
  for (int i = 0; i < 3; ++i) EXPECT_NE(w.stride(15.0, 6.0).context, "indoor");
  for (int i = 0; i < 5; ++i) EXPECT_NE(w.stride(0.2, 0.1).context, "indoor");
}

TEST(EnvironmentClassifier, DisturbedWithCornersIsIndoor) {
  Walker w;
  w.context = "outdoor";
  for (int i = 0; i < 30; ++i) w.stride(0.2, 0.1);
  std::string said;
  for (int i = 0; i < 30 && said != "indoor"; ++i) said = w.stride(12.0, 5.0, i % 8 == 7 ? 90.0 : 0.0).context;
  EXPECT_EQ(said, "indoor");
  // A clean patch of 10 strides inside does not make it outdoor (the long window).
  w.context = "indoor";
  for (int i = 0; i < 10; ++i) EXPECT_NE(w.stride(0.5, 0.5).context, "outdoor");
  // Disturbed strides end the run; then 11 clean in a row are not enough, the 12th is (out of
  // the door, long before the 20-stride window is 90 % clean).
  for (int i = 0; i < 10; ++i) w.stride(12.0, 5.0);
  for (int i = 0; i < 11; ++i) EXPECT_NE(w.stride(0.5, 0.5).context, "outdoor") << i;
  EXPECT_EQ(w.stride(0.5, 0.5).context, "outdoor");
  EXPECT_NE(w.last.reason.find("12 strides in a row"), std::string::npos) << w.last.reason;
}

TEST(EnvironmentClassifier, DisturbedAndStraightForTheWindowIsATunnelEvenOnAGentleBend) {
  Walker w;
  w.context = "outdoor";
  for (int i = 0; i < 40; ++i) w.stride(0.2, 0.1);
  // Into a tunnel with rails; a 300 m radius bend turns 1.4 / 300 rad per stride.
  int tunnel = 0, indoor = 0;
  for (int i = 0; i < 400; ++i) {
    const Proposal p = w.stride(i % 5 == 0 ? 1.0 : 8.0, 3.0, i > 100 ? 1.4 / 300.0 / kDeg : 0.0);
    tunnel += p.context == "tunnel";
    indoor += p.context == "indoor";
    if (p.context == "tunnel") w.context = "tunnel";
  }
  EXPECT_EQ(indoor, 0);
  EXPECT_GT(tunnel, 380);
}

// Indoors, a long straight that HDE snaps to the building's grid is a corridor (a hospital's
// are 180 m): it stays indoor. The same straight without a grid under it reads as a tunnel
// after straight_path_indoor_m (100 m).
TEST(EnvironmentClassifier, AStraightOnTheBuildingsGridIsACorridor) {
  for (bool grid : {true, false}) {
    Walker w;
    w.context = "indoor";
    for (int i = 0; i < 30; ++i) w.stride(12.0, 5.0, i % 8 == 7 ? 90.0 : 0.0);
    w.on_grid = grid;
    int tunnel = 0;
    for (int i = 0; i < 130; ++i) tunnel += w.stride(12.0, 5.0).context == "tunnel";  // 182 m
    if (grid) {
      EXPECT_EQ(tunnel, 0);
      EXPECT_EQ(w.last.context, "indoor");
      EXPECT_NE(w.last.reason.find("building's grid"), std::string::npos) << w.last.reason;
    } else {
      EXPECT_GT(tunnel, 50);
    }
  }
}

TEST(EnvironmentClassifier, ARestCorrectionOfThePdrHeadingIsNoCorner) {
  Walker w;
  w.context = "tunnel";
  for (int i = 0; i < 60; ++i) w.stride(8.0, 3.0);
  // A long stop: the PDR corrects 30 deg of drift; the walker goes on straight.
  EXPECT_EQ(w.stride(8.0, 3.0, 0.0, 30.0).context, "tunnel");
  for (int i = 0; i < 20; ++i) EXPECT_EQ(w.stride(8.0, 3.0).context, "tunnel");
}

TEST(EnvironmentClassifier, WithoutAReferenceItCanOnlySayUnknown) {
  Walker w;
  for (int i = 0; i < 9; ++i) EXPECT_EQ(w.stride(std::nullopt, std::nullopt).context, "");
  EXPECT_EQ(w.stride(std::nullopt, std::nullopt).context, "unknown");
  for (int i = 0; i < 50; ++i) EXPECT_EQ(w.stride(std::nullopt, std::nullopt, i % 7 ? 0.0 : 90.0).context, "unknown");
}

}  // namespace
}  // namespace pdrnav::environment
