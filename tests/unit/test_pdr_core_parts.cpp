// Detector, error-state filter and PDR core on synthetic input with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <Eigen/Cholesky>
#include <random>

#include "pdrnav/core/error_state_filter.hpp"
#include "pdrnav/core/initial_alignment.hpp"
#include "pdrnav/core/pdr_core.hpp"
#include "pdrnav/core/zero_velocity_detector.hpp"

namespace pdrnav {
namespace {

constexpr double kG = 9.80665;

TEST(ZeroVelocityDetector, StillIsStillAndSwingIsNot) {
  DetectorParameters p;
  ZeroVelocityDetector det(p, 200.0, kG);
  ASSERT_EQ(det.window_samples(), 5);
  std::vector<Eigen::Vector3d> w(5, Eigen::Vector3d(0.001, -0.001, 0.0005)), a(5, Eigen::Vector3d(0.3, 0.1, 9.8));
  const double t_still = det.statistic(w.data(), a.data(), 1);
  EXPECT_LT(t_still, p.threshold);
  EXPECT_TRUE(det.decide(t_still).still);
  std::vector<Eigen::Vector3d> ws(5, Eigen::Vector3d(0.5, 4.0, 0.2)), as(5, Eigen::Vector3d(12.0, 1.0, 3.0));
  const double t_swing = det.statistic(ws.data(), as.data(), 1);
  EXPECT_GT(t_swing, 10 * p.threshold);
  EXPECT_FALSE(det.decide(t_swing).still);
}

TEST(ZeroVelocityDetector, AdaptiveThresholdRisesWithTheGaitButNeverBelowBase) {
  DetectorParameters p;
  ZeroVelocityDetector det(p, 200.0, kG);
  // A brisk gait: stance valleys at 10^6 (above the base gamma), swing peaks at 10^8.
  double last_gamma = 0;
  for (int cycle = 0; cycle < 6; ++cycle) {
    for (int k = 0; k < 160; ++k) {
      const double log_t = k < 30 ? 6.0 : 8.0;
      last_gamma = det.decide(std::pow(10.0, log_t)).threshold;
    }
  }
  EXPECT_NEAR(std::log10(last_gamma), 6.0 + p.adaptive_fraction * 2.0, 1e-9);
  // The valley is detected as still, which the fixed base threshold would miss.
  EXPECT_TRUE(det.decide(1e6).still);
  EXPECT_GT(1e6, p.threshold);
  // Standing still for long: gamma falls back to, but never under, the base.
  for (int k = 0; k < 1000; ++k) last_gamma = det.decide(10.0).threshold;
  EXPECT_NEAR(last_gamma, p.threshold, 1e-6 * p.threshold);
}

TEST(ErrorStateFilter, BlockPropagationEqualsDenseTransition) {
  FilterParameters fp;
  ErrorStateFilter f(fp);
  f.reset(0.02, 0.01, 0.05, 0.001);
  // Make P dense and generic first.
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d fn(1.5, -0.7, 10.3);
  for (int k = 0; k < 50; ++k) f.propagate(r, fn, 0.005);
  f.rolling_contact_update(Eigen::Vector3d(0.01, 0.02, -0.01), Eigen::Vector3d(0.3, -0.2, 0.0), 0.05,
                           Eigen::Vector3d::Constant(0.01));
  const ErrorStateFilter::Matrix p0 = f.covariance();
  const double dt = 0.005;
  f.propagate(r, fn, dt);

  ErrorStateFilter::Matrix fd = ErrorStateFilter::Matrix::Identity();
  Eigen::Matrix3d skew;
  skew << 0, -fn.z(), fn.y(), fn.z(), 0, -fn.x(), -fn.y(), fn.x(), 0;
  fd.block<3, 3>(0, 3) = Eigen::Matrix3d::Identity() * dt;
  fd.block<3, 3>(3, 6) = -skew * dt;
  fd.block<3, 3>(3, 9) = -r * dt;
  fd.block<3, 3>(6, 12) = -r * dt;
  ErrorStateFilter::Matrix q = ErrorStateFilter::Matrix::Zero();
  q.diagonal().segment<3>(3).setConstant(fp.accel_noise_mps2 * fp.accel_noise_mps2 * dt);
  q.diagonal().segment<3>(6).setConstant(fp.gyro_noise_rad_s * fp.gyro_noise_rad_s * dt);
  q.diagonal().segment<3>(9).setConstant(fp.accel_bias_walk_mps2_sqrt_s * fp.accel_bias_walk_mps2_sqrt_s * dt);
  q.diagonal().segment<3>(12).setConstant(fp.gyro_bias_walk_rad_s_sqrt_s * fp.gyro_bias_walk_rad_s_sqrt_s * dt);
  q(15, 15) = fp.rolling_height_walk_m_sqrt_s * fp.rolling_height_walk_m_sqrt_s * dt;
  const ErrorStateFilter::Matrix expected = fd * p0 * fd.transpose() + q;
  EXPECT_LT((f.covariance() - expected).cwiseAbs().maxCoeff(), 1e-15 + 1e-12 * expected.cwiseAbs().maxCoeff());
}

// The rolling-contact update's block arithmetic is the textbook Kalman update with
// H = [0 I 0 0 0 -roll] and z = h roll - v.
TEST(ErrorStateFilter, RollingContactUpdateEqualsTheDenseKalmanUpdate) {
  FilterParameters fp;
  ErrorStateFilter f(fp);
  f.reset(0.02, 0.01, 0.05, 0.001);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.4, Eigen::Vector3d(-1, 2, 0.5).normalized()).toRotationMatrix();
  for (int k = 0; k < 80; ++k) f.propagate(r, Eigen::Vector3d(2.0, -1.0, 9.0), 0.005);
  const ErrorStateFilter::Matrix p0 = f.covariance();
  const Eigen::Vector3d v(0.12, -0.05, 0.02), roll(1.8, -0.6, 0.0), sigma(0.02, 0.03, 0.04);
  const double h = 0.07;
  const ErrorStateFilter::Vector dx = f.rolling_contact_update(v, roll, h, sigma);

  Eigen::Matrix<double, 3, ErrorStateFilter::kStates> hm = Eigen::Matrix<double, 3, ErrorStateFilter::kStates>::Zero();
  hm.block<3, 3>(0, ErrorStateFilter::kVel).setIdentity();
  hm.col(ErrorStateFilter::kRollingHeight) = -roll;
  const Eigen::Matrix3d s = hm * p0 * hm.transpose() + Eigen::Matrix3d(sigma.cwiseAbs2().asDiagonal());
  const Eigen::Matrix<double, ErrorStateFilter::kStates, 3> k = p0 * hm.transpose() * s.inverse();
  const ErrorStateFilter::Vector expected_dx = k * (h * roll - v);
  const ErrorStateFilter::Matrix expected_p = (ErrorStateFilter::Matrix::Identity() - k * hm) * p0;
  EXPECT_LT((dx - expected_dx).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((f.covariance() - expected_p).cwiseAbs().maxCoeff(), 1e-12 * p0.cwiseAbs().maxCoeff());
  // The height is learnt from the rolling velocity: a residual along roll moves it.
  EXPECT_NE(dx(ErrorStateFilter::kRollingHeight), 0.0);
}

TEST(ErrorStateFilter, ZeroVelocityUpdateRemovesVelocityErrorAndShrinksCovariance) {
  ErrorStateFilter f;
  f.reset(0.02, 0.01, 0.05, 0.001);
  for (int k = 0; k < 100; ++k) f.propagate(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, kG), 0.005);
  const double before = f.covariance().block(3, 3, 3, 3).trace();
  const Eigen::Vector3d v(0.2, -0.1, 0.05);
  const auto dx = f.rolling_contact_update(v, Eigen::Vector3d::Zero(), 0.05, Eigen::Vector3d::Constant(0.01));
  // The correction brings the velocity almost exactly to zero (measurement noise 0.01 m/s).
  EXPECT_LT((v + dx.segment<3>(ErrorStateFilter::kVel)).norm(), 0.01);
  EXPECT_LT(f.covariance().block(3, 3, 3, 3).trace(), 0.05 * before);
  // The covariance stays symmetric positive definite.
  EXPECT_LT((f.covariance() - f.covariance().transpose()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(Eigen::LLT<ErrorStateFilter::Matrix>(f.covariance()).info(), Eigen::Success);
}

ImuSample still_sample(double t, const Eigen::Quaterniond& q, const Eigen::Vector3d& gyro_bias, std::mt19937& rng) {
  std::normal_distribution<double> na(0.0, 0.005), nw(0.0, 0.001);
  ImuSample s;
  s.t = t;
  s.accel = q.conjugate() * Eigen::Vector3d(0, 0, kG) + Eigen::Vector3d(na(rng), na(rng), na(rng));
  s.gyro = gyro_bias + Eigen::Vector3d(nw(rng), nw(rng), nw(rng));
  return s;
}

TEST(PdrCore, StandingStillDoesNotDriftAndLearnsTheGyroBias) {
  std::mt19937 rng(7);
  const Eigen::Quaterniond q = quaternion_from_euler(0.2, -0.5, 0.3);
  const Eigen::Vector3d bias(0.004, -0.003, 0.002);
  PdrCore core;
  for (int k = 0; k < 200 * 60; ++k) core.push(still_sample(k * 0.005, q, bias, rng));
  core.finish();
  EXPECT_TRUE(core.aligned());
  EXPECT_LT(core.state().p.norm(), 0.01);
  // The vertical part from the zero yaw-rate update, within a few blocks; the horizontal part
  // through the tilt it would cause (slower: the attitude noise is set for a swinging foot).
  const Eigen::Vector3d err = core.state().q_nb * (core.gyro_bias() - bias);
  EXPECT_LT(std::abs(err.z()), 1e-4);
  EXPECT_LT(err.head<2>().norm(), 2e-3);
  EXPECT_LT(err.head<2>().norm(), 0.5 * bias.norm());
  // Standing still is one long stance: at most one footfall when it closes at the end.
  EXPECT_LE(core.stats().footfalls, 1u);
  EXPECT_GT(core.stats().still_samples, 11000u);
}

// A stride stance that turns slowly must not teach the ZARU a bias; a walker who stops for
// longer than zaru_min_stance_s must (a gyro bias drifts with temperature over a mission).
TEST(PdrCore, ZaruLearnsInRestsNotInStrideStances) {
  const Eigen::Vector3d bias(0.0, 0.0, 0.002);
  std::mt19937 rng(11);
  PdrCore core;
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  double t = 0;
  auto still = [&](int n, const Eigen::Vector3d& b, double extra_rate_z) {
    for (int k = 0; k < n; ++k, t += 0.005) {
      ImuSample s = still_sample(t, q, b, rng);
      s.gyro.z() += extra_rate_z;
      core.push(s);
    }
  };
  auto spin = [&](const Eigen::Vector3d& b) { still(60, b, 3.0); };  // closes the stance
  still(400, bias, 0.0);
  spin(bias);
  // A 0.5 s stance turning at 0.01 rad/s (a slow pivot): the bias stays.
  still(100, bias, 0.01);
  spin(bias);
  EXPECT_NEAR(core.gyro_bias().z(), bias.z(), 0.0005);
  // A 20 s stop after the bias has drifted by 0.004 rad/s: the bias follows.
  const Eigen::Vector3d drifted = bias + Eigen::Vector3d(0, 0, 0.004);
  still(4000, drifted, 0.0);
  EXPECT_NEAR(core.gyro_bias().z(), drifted.z(), 0.0005);
  EXPECT_EQ(core.stats().footfalls, 2u);
}

// A rest learns the vertical gyro bias as well as the rest's plain mean rate does (the white
// noise over the rest, N / sqrt(T)), at every rate. Weighting each 0.1-s block by its own
// scatter did not at 60 Hz (6 samples a block): a chance quiet block took over, and the
// error came out 1.24 times the optimum here (1.7 on simulated walks).
TEST(PdrCore, RestLearnsTheVerticalBiasAsWellAsItsMeanAtEveryRate) {
  const double density = 0.0012;  // rad/s/sqrt(Hz): the simulator's gyro (4.2 deg/sqrt(h))
  const double rest_s = 9.0, bias_z = 0.001;
  for (const double rate : {60.0, 100.0, 200.0}) {
    const double dt = 1.0 / rate;
    double sum_sq = 0.0;
    const int runs = 100;
    for (int run = 0; run < runs; ++run) {
      std::mt19937 rng(100 + run);
      std::normal_distribution<double> nw(0.0, density * std::sqrt(rate)), na(0.0, 0.005);
      PdrCore core;
      for (int k = 0; k * dt < rest_s; ++k) {
        ImuSample s;
        s.t = k * dt;
        s.accel = Eigen::Vector3d(na(rng), na(rng), kG + na(rng));
        s.gyro = Eigen::Vector3d(nw(rng), nw(rng), bias_z + nw(rng));
        core.push(s);
      }
      const double e = core.gyro_bias().z() - bias_z;
      sum_sq += e * e;
    }
    const double rms = std::sqrt(sum_sq / runs), optimum = density / std::sqrt(rest_s);
    EXPECT_LT(rms, 1.15 * optimum) << rate << " Hz";
  }
}

TEST(PdrCore, IrregularTimestampsAreCountedNeverFatal) {
  std::mt19937 rng(3);
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  PdrCore core;
  double t = 0;
  ImuSample prev;
  for (int k = 0; k < 4000; ++k) {
    ImuSample s = still_sample(t, q, Eigen::Vector3d::Zero(), rng);
    if (k % 500 == 100) s = prev;                              // duplicate row
    if (k % 500 == 200) s.t = prev.t;                          // repeated timestamp, new data
    if (k % 500 == 300) s.t = prev.t - 0.01;                   // time going backwards
    if (k % 500 == 400) s.t += 0.015;                          // a 20 ms step (inside the allowed gap)
    if (k == 3000) s.t += 2.0;                                 // a 2 s gap
    core.push(s);
    if (s.t > prev.t || k == 0) prev = s;
    t = std::max(t, s.t) + 0.005;
  }
  core.finish();
  const auto st = core.stats();
  EXPECT_EQ(st.timing.duplicate_rows, 8u);
  EXPECT_EQ(st.timing.repeated_timestamps, 8u);
  EXPECT_EQ(st.timing.time_reversals, 8u);
  EXPECT_GE(st.timing.gaps, 1u);
  EXPECT_GE(st.timing.longest_gap_s, 2.0);
  EXPECT_TRUE(core.state().p.allFinite());
  EXPECT_LT(core.state().p.norm(), 0.05);
}

// A clock stepped back is a new segment on a continuous navigation clock; a stray row that
// jumps back alone is undone when the old clock resumes.
TEST(TimestampGuard, AJumpBackIsANewSegmentAndAStrayRowIsNot) {
  TimestampGuard g{TimingParameters{}};
  g.set_nominal_dt(0.01);
  ImuSample s;
  double nav = 0.0;
  for (int k = 0; k <= 100; ++k) {
    s.t = 0.01 * k;
    s.gyro.x() = k;  // new data each row (not duplicates)
    g.step(s);
    nav = s.t;
  }
  s.t = 1.01 - 200.0;
  s.gyro.x() = 101;
  EXPECT_NEAR(g.step(s), 0.01, 1e-12);
  EXPECT_NEAR(s.t, nav + 0.01, 1e-9);  // continuous
  for (int k = 102; k < 120; ++k) {
    s.t = 0.01 * k - 200.0;
    s.gyro.x() = k;
    EXPECT_NEAR(g.step(s), 0.01, 1e-9);
    EXPECT_NEAR(s.t, 0.01 * k, 1e-9);
  }
  EXPECT_EQ(g.stats().clock_jumps, 1u);
  EXPECT_EQ(g.stats().time_reversals, 0u);
  EXPECT_NEAR(g.stats().first_jump.jump_s, 200.0, 1e-9);
  EXPECT_NEAR(g.stats().time_shift_s, 200.0, 1e-9);

  TimestampGuard h{TimingParameters{}};
  h.set_nominal_dt(0.01);
  for (int k = 0; k < 200; ++k) {
    s.t = 0.01 * k - (k == 100 ? 200.0 : 0.0);
    s.gyro.x() = k;
    const double dt = h.step(s);
    if (k > 0) {
      EXPECT_GT(dt, 0.0) << k;  // every row integrated
    }
    if (k > 100) {
      EXPECT_NEAR(s.t, 0.01 * k, 1e-9) << k;
    }
  }
  EXPECT_EQ(h.stats().clock_jumps, 0u);
  EXPECT_EQ(h.stats().stray_rows, 1u);
  EXPECT_EQ(h.stats().time_shift_s, 0.0);
}

TEST(TimestampGuard, TimestampsADoubleCannotResolveAreErrors) {
  TimestampGuard g{TimingParameters{}};
  ImuSample s;
  s.t = 1.7e9;  // Unix time in s: fine (0.24 us)
  EXPECT_NO_THROW(g.step(s));
  s.t = 1e15;
  EXPECT_THROW(g.step(s), SampleTimeError);
  s.t = std::nan("");
  EXPECT_THROW(g.step(s), SampleTimeError);
}

}  // namespace
}  // namespace pdrnav
