#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "pdrnav/magnetometer/heading_filter.hpp"
#include "pdrnav/sdk/angles.hpp"

using namespace pdrnav::magnetometer;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

using pdrnav::angles::wrap_pi;
using pdrnav::angles::wrap_two_pi;

}  // namespace

TEST(MagHeadingFilter, ConvergesFromWrongSeed) {
  HeadingKalmanFilter f;
  f.seed(40.0 * kDeg, std::pow(30.0 * kDeg, 2));  // truth 10 deg, an honest variance
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.5 * kDeg);
  for (int k = 0; k < 30; ++k) {
    f.predict(0.0, 1.0);
    EXPECT_NE(f.update(10.0 * kDeg + n(rng)), UpdateOutcome::rejected) << k;
  }
  const double sigma = std::sqrt(f.heading_variance_rad2());
  EXPECT_NEAR(wrap_pi(f.heading_rad() - 10.0 * kDeg), 0.0, 3.0 * sigma);
  EXPECT_LT(std::sqrt(f.heading_variance_rad2()), 0.5 * kDeg);
}

TEST(MagHeadingFilter, ConfidentWrongSeedRecoversThroughForcedUpdates) {
  HeadingFilterParams p;
  p.gate_max_consecutive_rejections = 5;
  HeadingKalmanFilter f(p);
  f.seed(100.0 * kDeg, std::pow(0.5 * kDeg, 2));  // truth 10 deg, wrongly sure
  for (int k = 0; k < 20; ++k) {
    f.predict(0.0, 1.0);
    f.update(10.0 * kDeg);
  }
  EXPECT_EQ(f.statistics().gate_rejections, 5u);
  EXPECT_EQ(f.statistics().forced_updates, 1u);
  EXPECT_NEAR(wrap_pi(f.heading_rad() - 10.0 * kDeg), 0.0, 0.5 * kDeg);
}

TEST(MagHeadingFilter, FirstMeasurementSeedsAnUnseededFilter) {
  HeadingKalmanFilter f;
  EXPECT_FALSE(f.seeded());
  f.predict(0.2, 1.0);
  EXPECT_EQ(f.update(-10.0 * kDeg), UpdateOutcome::seeded);
  EXPECT_NEAR(f.heading_rad(), 350.0 * kDeg, 1e-12);
  EXPECT_NEAR(f.heading_variance_rad2(), std::pow(1.5 * kDeg, 2), 1e-15);
}

TEST(MagHeadingFilter, EstimatesConstantGyroBias) {
  // 1000 footfalls; the PDR increments gain 0.02 deg/s (clockwise) plus the nIMU's angle
  // random walk; the magnetometer headings have 1.5 deg sigma. The walker turns.
  const double bias = 0.02 * kDeg;
  HeadingKalmanFilter f;
  std::mt19937 rng(2024);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.9, 1.3);
  const double arw = std::sqrt(f.params().heading_process_noise_deg2_s) * kDeg;  // rad/sqrt(s)
  double truth = 200.0 * kDeg, t = 0.0;
  double se = 0.0, se_pdr = 0.0, pdr = truth;
  int counted = 0;
  f.seed(truth + 1.5 * kDeg * n(rng), std::pow(1.5 * kDeg, 2));
  for (int k = 1; k <= 1000; ++k) {
    const double dt = u(rng);
    t += dt;
    const double turn = (k % 50 == 0) ? 90.0 * kDeg : 2.0 * kDeg * std::sin(0.1 * k);
    truth = wrap_two_pi(truth + turn);
    const double dpsi = turn + bias * dt + arw * std::sqrt(dt) * n(rng);
    pdr += dpsi;
    f.predict(dpsi, dt);
    f.update(wrap_two_pi(truth + 1.5 * kDeg * n(rng)));
    if (k > 200) {
      se += std::pow(wrap_pi(f.heading_rad() - truth), 2);
      se_pdr += std::pow(wrap_pi(pdr - truth), 2);
      ++counted;
    }
  }
  const double rms = std::sqrt(se / counted);
  const double err = std::abs(f.bias_rad_s() - bias) / bias;
  std::printf("[ figures  ] bias %.4f deg/s (truth 0.0200, error %.1f %%, sigma %.4f), "
              "heading RMS %.3f deg (PDR alone %.2f deg), gate rejections %llu\n",
              f.bias_rad_s() / kDeg, 100.0 * err, std::sqrt(f.bias_variance_rad2_s2()) / kDeg,
              rms / kDeg, std::sqrt(se_pdr / counted) / kDeg,
              (unsigned long long)f.statistics().gate_rejections);
  EXPECT_LT(err, 0.25);
  EXPECT_LT(rms, 1.0 * kDeg);
  EXPECT_GT(std::sqrt(se_pdr / counted), 5.0 * kDeg);  // the filter did the work
}

TEST(MagHeadingFilter, PredictionOnlyGrowsVarianceAsQSays) {
  HeadingFilterParams p;
  p.bias_random_walk_deg_s_sqrt_s = 0.0;  // closed form: P00 = P0 + q t + sb^2 t^2 + sum (f dpsi)^2
  HeadingKalmanFilter f(p);
  const double p0 = std::pow(1.0 * kDeg, 2);
  f.seed(45.0 * kDeg, p0);
  const double q = p.heading_process_noise_deg2_s * kDeg * kDeg;
  const double sb2 = std::pow(p.bias_prior_sigma_deg_s * kDeg, 2);
  double t = 0.0, expected_heading = 45.0 * kDeg, prev_var = p0, turn_var = 0.0;
  for (int k = 0; k < 300; ++k) {
    const double dt = 1.1, dpsi = (k % 2 ? 3.0 : -2.0) * kDeg;
    f.predict(dpsi, dt);
    t += dt;
    turn_var += std::pow(p.turn_noise_fraction * dpsi, 2);
    expected_heading += dpsi;  // bias estimate is 0: the increments are taken as they are
    EXPECT_GT(f.heading_variance_rad2(), prev_var);
    prev_var = f.heading_variance_rad2();
  }
  EXPECT_NEAR(f.heading_rad(), wrap_two_pi(expected_heading), 1e-9);
  EXPECT_NEAR(f.heading_variance_rad2(), p0 + q * t + sb2 * t * t + turn_var, 1e-12);
  EXPECT_NEAR(f.bias_variance_rad2_s2(), sb2, 1e-18);
  EXPECT_EQ(f.statistics().updates_applied, 0u);
}

namespace {
// A straight at 170 deg with a magnetic reading (1.5 deg noise) at every footfall, a U-turn in
// 3 footfalls that the gyros make 1 % too long (1.8 deg), then 10 footfalls at 350 deg: the
// heading's error (deg) at their end.
double error_after_a_u_turn_deg(double turn_noise_fraction, unsigned seed) {
  HeadingFilterParams p;
  p.turn_noise_fraction = turn_noise_fraction;
  HeadingKalmanFilter f(p);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.5 * kDeg);
  double truth = 170.0 * kDeg;
  f.seed(truth, std::pow(1.5 * kDeg, 2));
  auto footfall = [&](double turn) {
    truth = wrap_two_pi(truth + turn);
    f.predict(1.01 * turn, 1.05);
    f.update(wrap_two_pi(truth + n(rng)));
  };
  for (int k = 0; k < 60; ++k) footfall(0.0);
  for (int k = 0; k < 3; ++k) footfall(60.0 * kDeg);
  for (int k = 0; k < 10; ++k) footfall(0.0);
  return wrap_pi(f.heading_rad() - truth) / kDeg;
}
}  // namespace

TEST(MagHeadingFilter, ATurnsErrorIsLeftToTheReadingsAfterIt) {
  // After a minute of readings the filter is sure of its heading to ~0.35 deg. Without a
  // turn term it takes a U-turn's 1.8 deg as given and lets the readings remove it at its
  // steady pace (a gain of ~0.05 a reading); with 1 % of each footfall's turn as noise the
  // readings after the turn weigh more. Seeds 1-64, the mean error 10 footfalls after the
  // turn: 0.26 deg, against 0.75 without.
  double with = 0.0, without = 0.0;
  for (unsigned seed = 1; seed <= 64; ++seed) {
    with += error_after_a_u_turn_deg(0.01, seed) / 64.0;
    without += error_after_a_u_turn_deg(0.0, seed) / 64.0;
  }
  std::printf("[ figures  ] 10 footfalls after a U-turn: %.2f deg with the turn term, %.2f without\n", with, without);
  EXPECT_LT(std::abs(with), 0.5 * std::abs(without));
  EXPECT_GT(std::abs(without), 0.5);
}

TEST(MagHeadingFilter, BiasSignFollowsEq17) {
  // The PDR gains 0.1 deg/s clockwise while the magnetometer says the walker stands still:
  // the bias converges to +0.1 deg/s, and then 10 s with 1 deg of PDR increment and no true
  // turn leaves the heading where it was (Eq. 17 subtracts dt * bias).
  HeadingKalmanFilter f;
  f.seed(0.0, 1e-6);
  for (int k = 0; k < 2000; ++k) {
    f.predict(0.1 * kDeg, 1.0);
    f.update(0.0, std::pow(0.2 * kDeg, 2));
  }
  EXPECT_NEAR(f.bias_rad_s(), 0.1 * kDeg, 0.005 * kDeg);
  const double h0 = f.heading_rad();
  f.predict(1.0 * kDeg, 10.0);
  EXPECT_NEAR(wrap_pi(f.heading_rad() - h0), 0.0, 0.05 * kDeg);
}

TEST(MagHeadingFilter, WrapsAcrossNorth) {
  HeadingKalmanFilter f;
  f.seed(359.0 * kDeg, std::pow(2.0 * kDeg, 2));
  f.predict(0.0, 1.0);
  EXPECT_EQ(f.update(1.0 * kDeg), UpdateOutcome::applied);
  EXPECT_NEAR(f.last_innovation_rad(), 2.0 * kDeg, 1e-12);
  // The estimate went up across north: it is near 0 or just above, never 360 or negative.
  double truth = 355.0 * kDeg;
  f.seed(truth, std::pow(1.0 * kDeg, 2));
  for (int k = 0; k < 20; ++k) {
    f.predict(1.0 * kDeg, 1.0);
    truth = wrap_two_pi(truth + 1.0 * kDeg);
    f.update(truth);
    EXPECT_GE(f.heading_rad(), 0.0);
    EXPECT_LT(f.heading_rad(), kTwoPi);
    EXPECT_NEAR(wrap_pi(f.heading_rad() - truth), 0.0, 0.1 * kDeg) << k;
  }
  // Left across north too (a fresh filter: zero bias estimate).
  HeadingKalmanFilter g;
  g.seed(2.0 * kDeg, 1e-4);
  g.predict(-5.0 * kDeg, 1.0);
  EXPECT_NEAR(g.heading_rad(), 357.0 * kDeg, 1e-12);
  g.seed(-0.5 * kDeg, 1e-4);
  EXPECT_NEAR(g.heading_rad(), 359.5 * kDeg, 1e-12);
}

TEST(MagHeadingFilter, GateRejectsFortyDegreeOutlier) {
  HeadingKalmanFilter f;
  f.seed(80.0 * kDeg, std::pow(1.5 * kDeg, 2));
  for (int k = 0; k < 20; ++k) {
    f.predict(0.0, 1.0);
    f.update(80.0 * kDeg);
  }
  const auto x = f.state();
  const auto P = f.covariance();
  f.predict(0.0, 1.0);
  const double var_before = f.heading_variance_rad2();
  EXPECT_EQ(f.update(120.0 * kDeg), UpdateOutcome::rejected);
  EXPECT_GT(f.last_nis(), f.params().gate_chi2);
  EXPECT_EQ(f.statistics().gate_rejections, 1u);
  EXPECT_NEAR(f.heading_rad(), x(0), 1e-9);                  // untouched
  EXPECT_DOUBLE_EQ(f.heading_variance_rad2(), var_before);
  EXPECT_LE(P(0, 0), var_before);
  // Disabled gate: the outlier goes in.
  HeadingFilterParams p;
  p.gate_enabled = false;
  HeadingKalmanFilter g(p);
  g.seed(80.0 * kDeg, std::pow(1.5 * kDeg, 2));
  EXPECT_EQ(g.update(120.0 * kDeg), UpdateOutcome::applied);
  EXPECT_GT(g.heading_rad(), 90.0 * kDeg);
}

TEST(MagHeadingFilter, IgnoresInvalidInput) {
  HeadingKalmanFilter f;
  f.seed(1.0, 1e-4);
  EXPECT_EQ(f.update(std::nan("")), UpdateOutcome::invalid);
  EXPECT_EQ(f.update(1.0, 0.0), UpdateOutcome::invalid);
  f.predict(std::nan(""), 1.0);
  EXPECT_EQ(f.heading_rad(), 1.0);
  EXPECT_EQ(f.statistics().invalid_inputs, 3u);
}
