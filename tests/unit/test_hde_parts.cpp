// The parts of heuristic drift elimination (plugins/hde): the drift filter, the straight-leg
// detector, the dominant directions and the measured weight of a disturbed magnetometer.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "hde_test_walk.hpp"
#include "pdrnav/hde/dominant_directions.hpp"
#include "pdrnav/hde/drift_filter.hpp"
#include "pdrnav/hde/magnetic_noise_estimate.hpp"
#include "pdrnav/hde/straight_leg_detector.hpp"

using namespace pdrnav::hde;
using hde_test::default_params;
using hde_test::kDeg;
using hde_test::wrap_pi;

namespace {
constexpr double kDegH = kDeg / 3600.0;
}

TEST(HdeDriftFilter, LearnsAConstantDriftAlongAStraightStretch) {
  // The PDR's walked direction gains 50 deg/h along a straight of unknown direction: the
  // correction must lose it at the same rate.
  DriftFilter f(default_params().filter);
  f.follow(0.0, (1.0 * kDeg) * (1.0 * kDeg));
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 2.0 * kDeg);
  const double r = (2.0 * kDeg) * (2.0 * kDeg);
  for (int k = 0; k < 400; ++k) {
    f.predict(1.1, 0.0);
    const double psi = 0.3 + 50.0 * kDegH * 1.1 * (k + 1) + n(rng);
    if (!f.has_leg())
      f.start_leg_from_stride(psi, r, 0.0);
    else
      f.update(psi, r, 0.0);
  }
  EXPECT_NEAR(f.drift_rad_s() / kDegH, -50.0, 10.0);
  // A relative constraint: the correction's own uncertainty never drops below where it began.
  EXPECT_GT(f.correction_variance_rad2(), (0.9 * kDeg) * (0.9 * kDeg));
}

TEST(HdeDriftFilter, LegAlongAKnownDirectionFixesTheCorrection) {
  DriftFilter f(default_params().filter);
  f.follow(0.0, (5.0 * kDeg) * (5.0 * kDeg));
  f.start_leg(90.0 * kDeg, (1.5 * kDeg) * (1.5 * kDeg));
  // The PDR sees the corridor at 86 deg: 4 deg off, shared between the heading (5 deg sigma)
  // and the walker's path (1.5 deg): 4 * 25 / 27.25 to the correction.
  for (int k = 0; k < 30; ++k) f.update(86.0 * kDeg, (2.0 * kDeg) * (2.0 * kDeg), 0.0);
  EXPECT_NEAR(f.correction_rad() / kDeg, 4.0 * 25.0 / 27.25, 0.1);
  EXPECT_LT(std::sqrt(f.correction_variance_rad2()) / kDeg, 1.6);  // bounded by the path scatter
}

TEST(HdeDriftFilter, FollowingKeepsTheDriftAndShiftsDoNotTouchVariances) {
  DriftFilter f(default_params().filter);
  f.shift_drift(20.0 * kDegH);
  const double pdd = f.drift_variance();
  f.follow(0.2, 1e-4);
  EXPECT_DOUBLE_EQ(f.drift_rad_s(), 20.0 * kDegH);
  EXPECT_DOUBLE_EQ(f.drift_variance(), pdd);
  f.shift_correction(-0.05);
  EXPECT_NEAR(f.correction_rad(), 0.15, 1e-12);
  EXPECT_DOUBLE_EQ(f.correction_variance_rad2(), 1e-4);
  f.predict(10.0, 0.0);
  EXPECT_NEAR(f.correction_rad(), 0.15 + 200.0 * kDegH, 1e-12);
}

namespace {
StraightLegDetector detector() { return StraightLegDetector(default_params().leg); }
LegBreak add(StraightLegDetector& d, double t, double dir_deg, double len = 1.3, double dt = 1.1, bool rest = false) {
  return d.add(t, dir_deg * kDeg, len, dt, rest, 0.0, (10.0 * kDegH) * (10.0 * kDegH));
}
}  // namespace

TEST(HdeStraightLegDetector, FourAgreeingStridesMakeALegAndATurnEndsIt) {
  StraightLegDetector d = detector();
  double t = 0;
  for (double dir : {10.0, 12.0, 9.0}) EXPECT_EQ(add(d, t += 1.1, dir), LegBreak::none);
  EXPECT_FALSE(d.straight());
  EXPECT_EQ(add(d, t += 1.1, 11.0), LegBreak::none);
  EXPECT_TRUE(d.straight());
  EXPECT_EQ(add(d, t += 1.1, 55.0), LegBreak::turn);
  EXPECT_EQ(d.ended_leg().size(), 4u);
  EXPECT_EQ(d.run().size(), 1u);
}

TEST(HdeStraightLegDetector, ShortStridesAndStandingBreakALegButASplitStanceDoesNot) {
  StraightLegDetector d = detector();
  double t = 0;
  for (int i = 0; i < 5; ++i) add(d, t += 1.1, 0.0);
  // One stance split in two by the zero-velocity detector: 1 cm, 0.15 s.
  EXPECT_EQ(add(d, t += 0.15, 40.0, 0.01, 0.15), LegBreak::none);
  EXPECT_EQ(d.run().size(), 5u);
  // Shuffling: a 0.3-m stride at the normal pace.
  EXPECT_EQ(add(d, t += 1.1, 0.0, 0.3), LegBreak::short_stride);
  EXPECT_TRUE(d.run().empty());
  for (int i = 0; i < 5; ++i) add(d, t += 1.1, 0.0);
  // Stood for 8 s, then walked on.
  EXPECT_EQ(add(d, t += 8.0, 0.0, 1.3, 8.0), LegBreak::standing);
  EXPECT_EQ(d.run().size(), 1u);
  for (int i = 0; i < 5; ++i) add(d, t += 1.1, 0.0);
  EXPECT_EQ(add(d, t += 1.1, 0.0, 1.3, 1.1, true), LegBreak::rest);
  EXPECT_TRUE(d.run().empty());
}

TEST(HdeStraightLegDetector, GentleCurveIsFoundButAStraightWithKnownDriftIsNot) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.5);
  // A 60-m radius curve turns 1.2 deg per stride: well within the spread of any four strides.
  {
    StraightLegDetector d = detector();
    double t = 0, dir = 0;
    LegBreak b = LegBreak::none;
    int k = 0;
    for (; k < 40 && b == LegBreak::none; ++k) b = add(d, t += 1.1, (dir += 1.3 / 60.0 / kDeg) + n(rng));
    EXPECT_EQ(b, LegBreak::curve);
    EXPECT_LT(k, 15);
  }
  // 200 m straight whose PDR direction drifts at 60 deg/h, a drift the filter knows.
  {
    StraightLegDetector d = detector();
    double t = 0;
    for (int k = 0; k < 150; ++k) {
      t += 1.1;
      const double dir = 60.0 * kDegH * t / kDeg + n(rng);
      ASSERT_EQ(d.add(t, dir * kDeg, 1.3, 1.1, false, 60.0 * kDegH * -1.0, (10.0 * kDegH) * (10.0 * kDegH)),
                LegBreak::none)
          << k;
    }
  }
}

TEST(HdeStraightLegDetector, AReferenceDriftLearntSinceTheRunBeganFindsAGentleBend) {
  // 250 s of straight, then a 900-m radius bend (0.064 deg per metre: 270 deg/h at 1.2 m/s),
  // a drift of 30 deg/h. Against the drift the run began with (a portal's prior, 95 deg/h,
  // grown by its wander over the straight) the bend passes for drift; against one learnt
  // since from strides outside the test's window (40 deg/h) it is found within 90 m of it.
  std::mt19937 rng(6);
  std::normal_distribution<double> n(0.0, 1.5);
  const double prior = (95.0 * kDegH) * (95.0 * kDegH), learnt = (40.0 * kDegH) * (40.0 * kDegH);
  auto bend_found_after = [&](bool reference) {
    StraightLegDetector d(default_params(Mode::straight_path).leg);
    double t = 0, dir = 0;
    for (int k = 0; k < 300; ++k) {
      t += 1.1;
      if (k >= 230) dir += 1.3 * 0.064;  // deg per stride
      const double drift = 30.0 * kDegH * t / kDeg;
      if (d.add(t, (dir + drift + n(rng)) * kDeg, 1.3, 1.1, false, -30.0 * kDegH, prior) == LegBreak::curve)
        return k - 230;
      if (reference) d.update_reference_drift(-30.0 * kDegH, learnt);
    }
    return 1000;
  };
  EXPECT_GT(bend_found_after(false), 70);  // not within 90 m of the bend
  EXPECT_LT(bend_found_after(true), 70);
}

TEST(HdeStraightLegDetector, BendStartFindsWhereAStraightBeginsToBend) {
  std::deque<LegStride> leg;
  double s = 0;
  for (int i = 0; i < 40; ++i) {
    LegStride st;
    st.id = static_cast<std::uint64_t>(i);
    st.t_s = 1.1 * i;
    st.length_m = 1.3;
    st.distance_m = (s += 1.3);
    st.direction_rad = (i < 25 ? 0.0 : 0.5 * (i - 24)) * kDeg;
    leg.push_back(st);
  }
  EXPECT_NEAR(static_cast<double>(bend_start(leg)), 24.0, 1.0);
}

namespace {
DominantDirections grid() {
  return DominantDirections(DominantDirectionsParams{90.0 * kDeg, 5.0 * kDeg, 2, 8});
}
}  // namespace

TEST(HdeDominantDirections, NearestDirectionAndOffset) {
  DominantDirections g = grid();
  g.set_reference(35.0 * kDeg, GridSource::configured, true);
  const auto n = g.nearest(128.0 * kDeg);
  EXPECT_NEAR(n.direction_rad / kDeg, 125.0, 1e-9);
  EXPECT_NEAR(n.offset_rad / kDeg, 3.0, 1e-9);
  EXPECT_NEAR(g.nearest(-50.0 * kDeg).direction_rad / kDeg, 305.0, 1e-9);
  EXPECT_NEAR(g.nearest(170.0 * kDeg).offset_rad / kDeg, -45.0, 1e-9);
}

TEST(HdeDominantDirections, LearnsFromLegsInDifferentDirectionsOnly) {
  DominantDirections g = grid();
  // The same direction twice says nothing about a grid.
  EXPECT_FALSE(g.offer_leg(1, 35.0 * kDeg, 1e-4, false));
  EXPECT_FALSE(g.offer_leg(2, 36.0 * kDeg, 1e-4, false));
  // A leg at right angles does; the better-known leg weighs more.
  EXPECT_TRUE(g.offer_leg(3, 127.0 * kDeg, 4e-4, false));
  EXPECT_EQ(g.source(), GridSource::learned);
  EXPECT_NEAR(g.reference_rad() / kDeg, 35.7, 0.2);
}

TEST(HdeDominantDirections, DisagreeingOrWithdrawnLegsDoNotMakeAGrid) {
  DominantDirections g = grid();
  EXPECT_FALSE(g.offer_leg(1, 10.0 * kDeg, 1e-4, false));
  EXPECT_FALSE(g.offer_leg(2, 112.0 * kDeg, 1e-4, false));  // 12 deg off the right angle
  g.withdraw(2);
  EXPECT_EQ(g.candidates(), 1u);
  // A leg walked in another frame (now absolute) cannot be compared with the old ones.
  EXPECT_FALSE(g.offer_leg(3, 100.0 * kDeg, 1e-4, true));
  EXPECT_EQ(g.candidates(), 1u);
}

namespace {
// The variance per reading that MagneticNoiseEstimate measures on n residuals made by next().
template <class Next>
double measured_variance(std::size_t n, Next next, bool* ready_early = nullptr) {
  MagneticNoiseEstimate e;
  for (std::size_t i = 0; i < n; ++i) {
    e.add(next(i));
    if (ready_early && i + 1 == 95) *ready_early = e.ready();
  }
  EXPECT_TRUE(e.ready());
  return e.variance_rad2();
}
}  // namespace

TEST(HdeMagneticNoiseEstimate, WhiteReadingsAreWorthTheirOwnScatter) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 8.0 * kDeg);
  bool early = true;
  const double v = measured_variance(2000, [&](std::size_t) { return n(rng); }, &early);
  EXPECT_FALSE(early);  // 95 readings are not enough to say
  EXPECT_NEAR(std::sqrt(v) / kDeg, 8.0, 1.2);
}

TEST(HdeMagneticNoiseEstimate, APeriodicPatternAveragesOutWithinAPeriod) {
  // The simulated rails: +-8 deg, 27 strides (35 m) a period, 1 deg of noise. A bend's mean
  // of such readings is good to a fraction of a degree, but batches shorter than a period
  // (12 strides) do not cancel, and the largest scale counts: ~14 deg a reading, a third of the
  // prior's 40 deg (eight times its weight), never less than the readings' own scatter (5.7).
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0.0, 1.0 * kDeg);
  const double v = measured_variance(
      600, [&](std::size_t i) { return 8.0 * kDeg * std::sin(2.0 * std::numbers::pi * i / 27.0) + n(rng); });
  EXPECT_GT(std::sqrt(v) / kDeg, std::sqrt(32.0 + 1.0));
  EXPECT_LT(std::sqrt(v) / kDeg, 20.0);
}

TEST(HdeMagneticNoiseEstimate, APeriodicPatternWeighsTheSameWhereverTheReadingsBegin) {
  // The rails of the simulated tunnels: +-8 deg, 35 m a period, 24 strides of 1.48 m. Twice
  // the smallest batch: with disjoint batches the 12-stride means alternated by up to +-5
  // deg, or hardly at all, depending on the phase at which the first batch began: 5.7 to 17.9
  // deg a reading over the phases below, for the same tunnel. Every window counting
  // (overlapping batch means), 12.5 to 12.6.
  double lo = 1e9, hi = 0.0;
  for (int phase = 0; phase < 24; phase += 2) {
    const double v = measured_variance(
        300, [&](std::size_t i) { return 8.0 * kDeg * std::sin(2.0 * std::numbers::pi * (i + phase) / 24.0); });
    lo = std::min(lo, std::sqrt(v) / kDeg);
    hi = std::max(hi, std::sqrt(v) / kDeg);
  }
  std::printf("[ figures  ] a reading is worth %.1f to %.1f deg over the phases\n", lo, hi);
  EXPECT_LT(hi / lo, 1.1);
}

TEST(HdeMagneticNoiseEstimate, AFieldCorrelatedOverManyStridesWeighsLittle) {
  // Welds and joints: a first-order Gauss-Markov pattern, 8 deg, correlated over 20 strides.
  // As white noise a reading is worth 8 sqrt((1 + a) / (1 - a)) = 50 deg; the largest batches
  // (48 strides) see most of that, far more than the 8-deg scatter.
  std::mt19937 rng(5);
  const double a = std::exp(-1.0 / 20.0);
  std::normal_distribution<double> n(0.0, 8.0 * kDeg * std::sqrt(1.0 - a * a));
  double x = 0.0;
  const double v = measured_variance(4000, [&](std::size_t) { return x = a * x + n(rng); });
  EXPECT_GT(std::sqrt(v) / kDeg, 30.0);
  EXPECT_LT(std::sqrt(v) / kDeg, 60.0);
}

TEST(HdeMagneticNoiseEstimate, ABreakStartsNewBatchesAndResetForgets) {
  MagneticNoiseEstimate e;
  // 90 readings in runs of 10: no batch of 12 ever completes, so nothing is known.
  for (int run = 0; run < 9; ++run) {
    for (int i = 0; i < 10; ++i) e.add((i % 2 ? 5.0 : -5.0) * kDeg);
    e.break_run();
  }
  EXPECT_EQ(e.readings(), 90u);
  EXPECT_FALSE(e.ready());
  for (int i = 0; i < 200; ++i) e.add((i % 2 ? 5.0 : -5.0) * kDeg);
  EXPECT_TRUE(e.ready());
  e.reset();
  EXPECT_FALSE(e.ready());
  EXPECT_EQ(e.readings(), 0u);
}
