#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include <Eigen/Geometry>

#include "pdrnav/magnetometer/disturbance_detector.hpp"

using namespace pdrnav::magnetometer;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kF = 50.0;          // uT
constexpr double kDip = 65.0 * kDeg;

// A walk with turns: the magnetometer sees the true heading with the noise of a calibrated,
// stance-averaged reading (on the simulated trail clean footfalls stay within 0.45 %, 0.6 deg
// of dip and 0.75 deg/s; these are 1-sigma values near those bounds' thirds), the PDR
// increments carry gyro noise. Disturbances are injected by the tests.
struct Walk {
  std::mt19937 rng{12345};
  double heading = 0.3;
  double field_noise_uT = 0.1;       // 0.2 %
  double dip_noise_deg = 0.2;        // accelerometer tilt at the footfall
  double heading_noise_deg = 0.3;
  double gyro_noise_deg = 0.1;       // per stride

  DisturbanceInput next(std::size_t k) {
    std::normal_distribution<double> n(0.0, 1.0);
    std::uniform_real_distribution<double> u(0.9, 1.3);
    // Gentle curves, a sharp 90-deg turn every 40 strides.
    const double turn = (k % 40 == 39) ? 90.0 * kDeg : 3.0 * kDeg * std::sin(0.05 * double(k));
    heading += turn;
    DisturbanceInput in;
    in.dt_s = u(rng);
    in.pdr_heading_increment_rad = turn + gyro_noise_deg * kDeg * n(rng);
    const double mag = heading + heading_noise_deg * kDeg * n(rng);
    in.mag_heading_rad = std::fmod(mag + 20.0 * std::numbers::pi, 2.0 * std::numbers::pi);
    in.field_magnitude_uT = kF + field_noise_uT * n(rng);
    in.dip_rad = kDip + dip_noise_deg * kDeg * n(rng);
    return in;
  }
};

Walk quiet_walk() {
  Walk w;
  w.field_noise_uT = w.dip_noise_deg = w.heading_noise_deg = w.gyro_noise_deg = 0.0;
  return w;
}

}  // namespace

TEST(MagDisturbance, FieldGeometryLevelsTheField) {
  // Field in ENU: north and down; the foot faces east-north-east, rolled and pitched.
  const Eigen::Vector3d m_enu(0.0, kF * std::cos(kDip), -kF * std::sin(kDip));
  const double roll = 12.0 * kDeg, pitch = -8.0 * kDeg, yaw = 30.0 * kDeg;
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX())).toRotationMatrix();
  const auto g = field_geometry(R.transpose() * m_enu, roll, pitch);
  EXPECT_NEAR(g.magnitude_uT, kF, 1e-9);
  EXPECT_NEAR(g.dip_rad, kDip, 1e-9);
  // A wrong tilt shows up as a wrong dip.
  EXPECT_GT(std::abs(field_geometry(R.transpose() * m_enu, 0.0, 0.0).dip_rad - kDip), 5.0 * kDeg);
}

// A noisier sensor (1 % field, 0.7 deg dip, 1.5 deg heading per footfall) needs the paper's
// looser thresholds: with them it is as rarely flagged.
TEST(MagDisturbance, NoisySensorWithLooseThresholdsIsRarelyFlagged) {
  DisturbanceParams p;
  p.field_strength_threshold_fraction = 0.08;
  p.dip_threshold_deg = 3.0;
  p.turn_rate_threshold_deg_s = 7.0;
  DisturbanceDetector det(p);
  Walk w;
  w.field_noise_uT = 0.5;
  w.dip_noise_deg = 0.7;
  w.heading_noise_deg = 1.5;
  std::size_t flagged = 0, judged = 0;
  for (std::size_t k = 0; k < 3000; ++k) {
    const auto r = det.update(w.next(k));
    judged += !r.no_reference;
    flagged += r.disturbed && !r.no_reference;
  }
  std::printf("[ figures  ] noisy sensor, loose thresholds: false-flag rate %.2f %%\n", 100.0 * double(flagged) / double(judged));
  EXPECT_LT(double(flagged) / double(judged), 0.05);
}

TEST(MagDisturbance, CleanNoisyWalkIsRarelyFlagged) {
  DisturbanceDetector det;
  Walk w;
  const std::size_t n = 3000;
  std::size_t after_startup = 0, flagged = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const auto r = det.update(w.next(k));
    if (!r.no_reference) {
      ++after_startup;
      flagged += r.disturbed;
    }
  }
  ASSERT_TRUE(det.reference().has_value());
  EXPECT_FALSE(det.reference()->from_igrf);
  EXPECT_NEAR(det.reference()->field_magnitude_uT, kF, 0.3);  // median of 10: sigma ~0.04 uT
  EXPECT_NEAR(det.reference()->dip_rad, kDip, 0.3 * kDeg);  // sigma ~0.08 deg
  const double rate = double(flagged) / double(after_startup);
  const auto& s = det.statistics();
  std::printf("[ figures  ] clean false-flag rate %.2f %% (%zu / %zu; triggers F %llu, I %llu, "
              "rate %llu)\n", 100.0 * rate, flagged, after_startup,
              (unsigned long long)s.field_strength_triggers, (unsigned long long)s.dip_triggers,
              (unsigned long long)s.turn_rate_triggers);
  EXPECT_LT(rate, 0.05);
  EXPECT_EQ(s.measurements, n);
  EXPECT_EQ(s.no_reference, n - after_startup);
}

TEST(MagDisturbance, FlagsFieldStrengthStepAndHolds) {
  DisturbanceParams p;
  p.hold_measurements = 4;
  DisturbanceDetector det(p);
  Walk w = quiet_walk();
  for (std::size_t k = 0; k < 50; ++k) EXPECT_EQ(det.update(w.next(k)).disturbed, k < 9) << k;
  for (std::size_t k = 50; k < 60; ++k) {
    auto in = w.next(k);
    in.field_magnitude_uT *= 1.15;
    const auto r = det.update(in);
    EXPECT_TRUE(r.disturbed && r.field_strength) << k;
    EXPECT_NEAR(r.field_error_fraction, 0.15, 1e-9);
  }
  for (std::size_t k = 60; k < 64; ++k) {
    const auto r = det.update(w.next(k));
    EXPECT_TRUE(r.disturbed && r.held && !r.field_strength) << k;
  }
  EXPECT_FALSE(det.update(w.next(64)).disturbed);
  EXPECT_EQ(det.statistics().field_strength_triggers, 10u);
  EXPECT_EQ(det.statistics().held, 4u);
  EXPECT_EQ(det.statistics().episodes, 2u);  // start-up and the step
}

TEST(MagDisturbance, DetectsStepsInNoise) {
  // Detection rate with realistic noise: a 15 % field step, a 5-deg dip change, a 15-deg
  // magnetometer heading jump the gyro did not see.
  DisturbanceDetector det;
  Walk w;
  for (std::size_t k = 0; k < 30; ++k) det.update(w.next(k));
  ASSERT_TRUE(det.reference().has_value());
  std::size_t field_hits = 0, dip_hits = 0, rate_hits = 0, trials = 0;
  for (std::size_t k = 30; k < 3030; k += 10) {
    for (std::size_t j = 0; j < 6; ++j) det.update(w.next(k + j));  // settle past the hold
    auto in = w.next(k + 6);
    const int kind = int((k / 10) % 3);
    if (kind == 0) in.field_magnitude_uT *= (k % 20 ? 1.15 : 0.85);
    if (kind == 1) in.dip_rad += (k % 20 ? 5.0 : -5.0) * kDeg;
    if (kind == 2) in.mag_heading_rad += 15.0 * kDeg;
    const auto r = det.update(in);
    field_hits += kind == 0 && r.field_strength;
    dip_hits += kind == 1 && r.dip;
    rate_hits += kind == 2 && r.turn_rate;
    trials += kind == 0;
    for (std::size_t j = 7; j < 10; ++j) det.update(w.next(k + j));
  }
  std::printf("[ figures  ] detection: field 15 %% %zu/%zu, dip 5 deg %zu/%zu, "
              "heading jump 15 deg %zu/%zu\n",
              field_hits, trials, dip_hits, trials, rate_hits, trials);
  EXPECT_EQ(field_hits, trials);
  EXPECT_GE(double(dip_hits), 0.95 * double(trials));
  EXPECT_GE(double(rate_hits), 0.95 * double(trials));
}

TEST(MagDisturbance, FlagsDipChange) {
  DisturbanceDetector det;
  Walk w = quiet_walk();
  for (std::size_t k = 0; k < 20; ++k) det.update(w.next(k));
  auto in = w.next(20);
  in.dip_rad += 5.0 * kDeg;
  const auto r = det.update(in);
  EXPECT_TRUE(r.disturbed && r.dip && !r.field_strength && !r.turn_rate);
  EXPECT_NEAR(r.dip_error_rad, 5.0 * kDeg, 1e-12);
}

TEST(MagDisturbance, FlagsTurnRateDisagreementAcrossNorth) {
  DisturbanceDetector det;
  // A clean right turn across north is no disagreement: 350 -> 10 deg is +20 deg.
  DisturbanceInput in{kF, kDip, 350.0 * kDeg, 0.0, 1.0};
  for (int k = 0; k < 12; ++k) det.update(in);
  in.mag_heading_rad = 10.0 * kDeg;
  in.pdr_heading_increment_rad = 20.0 * kDeg;
  auto r = det.update(in);
  EXPECT_FALSE(r.disturbed);
  EXPECT_NEAR(r.turn_rate_error_rad_s, 0.0, 1e-12);
  // Short intervals are divided by the floor, not by 0.1 s.
  in.dt_s = 0.1;
  in.pdr_heading_increment_rad = 0.0;
  in.mag_heading_rad = 11.0 * kDeg;  // +1 deg in 0.1 s: 2 deg/s with the 0.5-s floor
  r = det.update(in);
  EXPECT_FALSE(r.turn_rate);
  EXPECT_NEAR(r.turn_rate_error_rad_s, 2.0 * kDeg, 1e-12);
  // The magnetometer swings 13 deg while the gyro sees nothing: 13 deg/s > 3 deg/s.
  in.dt_s = 1.0;
  in.mag_heading_rad = 358.0 * kDeg;
  r = det.update(in);
  EXPECT_TRUE(r.disturbed && r.turn_rate && !r.field_strength);
  EXPECT_NEAR(r.turn_rate_error_rad_s, -13.0 * kDeg, 1e-12);
  // Back to 11 deg: the rate is taken from the last clean reading (11 deg, 2 s ago), so the
  // clean reading does not fire; only the one-reading hold flags it.
  in.mag_heading_rad = 11.0 * kDeg;
  r = det.update(in);
  EXPECT_FALSE(r.turn_rate);
  EXPECT_NEAR(r.turn_rate_error_rad_s, 0.0, 1e-12);
  EXPECT_TRUE(r.held && r.disturbed);
  EXPECT_FALSE(det.update(in).disturbed);
}

TEST(MagDisturbance, SkippedFootfallsAreCarriedIntoTheRate) {
  DisturbanceDetector det;
  det.set_reference(kF, kDip);
  det.update({kF, kDip, 0.0, 0.0, 1.0});
  det.skip(30.0 * kDeg, 1.0);  // a footfall without a magnetometer reading
  const auto r = det.update({kF, kDip, 60.0 * kDeg, 30.0 * kDeg, 1.0});
  EXPECT_FALSE(r.turn_rate);
  EXPECT_NEAR(r.turn_rate_error_rad_s, 0.0, 1e-12);
}

TEST(MagDisturbance, StartupReferenceIsRobust) {
  DisturbanceParams p;
  p.startup_window_measurements = 5;
  DisturbanceDetector det(p);
  // A disturbed sample in the first window: the window is inconsistent and slides on.
  const double fields[] = {50.0, 50.2, 58.0, 49.9, 50.1, 50.0, 49.8, 50.3};
  for (double f : fields) det.update({f, kDip, 0.0, 0.0, 1.0});
  ASSERT_TRUE(det.reference().has_value());
  EXPECT_EQ(det.statistics().startup_windows_rejected, 3u);
  EXPECT_NEAR(det.reference()->field_magnitude_uT, 50.0, 1e-12);  // median of the last five
  EXPECT_EQ(det.statistics().no_reference, 7u);
}

TEST(MagDisturbance, IgrfReferenceNeedsNoStartup) {
  DisturbanceDetector det;
  det.set_reference(48.0, 60.0 * kDeg);
  auto r = det.update({48.5, 61.0 * kDeg, 0.0, 0.0, 1.0});
  EXPECT_FALSE(r.disturbed);
  r = det.update({48.0 * 1.1, 60.0 * kDeg, 0.0, 0.0, 1.0});
  EXPECT_TRUE(r.field_strength);
  EXPECT_TRUE(det.reference()->from_igrf);
}

TEST(MagDisturbance, InvalidInputIsFlagged) {
  DisturbanceDetector det;
  det.set_reference(kF, kDip);
  const auto r = det.update({std::nan(""), kDip, 0.0, 0.0, 1.0});
  EXPECT_TRUE(r.disturbed && r.invalid_input);
  EXPECT_EQ(det.statistics().invalid_inputs, 1u);
}

namespace {
// A clean reading (reference strength and dip, 1 s after the last) of `mag_deg`, with the
// filter's gyro-propagated heading `predicted_deg` +- `sigma_deg`.
DisturbanceInput against_prediction(double mag_deg, double predicted_deg, double sigma_deg) {
  DisturbanceInput in{kF, kDip, mag_deg * kDeg, 0.0, 1.0};
  in.predicted_heading_rad = predicted_deg * kDeg;
  in.predicted_variance_rad2 = std::pow(sigma_deg * kDeg, 2);
  return in;
}
DisturbanceDetector with_igrf_reference() {
  DisturbanceDetector det;
  det.set_reference(kF, kDip);
  return det;
}
}  // namespace

// A sideways bend of the field (a steel rail beside the walkway): strength and dip stay, the
// rate of turn changes slowly, only the gyro-propagated heading tells.
TEST(MagDisturbance, HeadingConsistencyFlagsASlowSidewaysBend) {
  DisturbanceDetector det = with_igrf_reference();
  DisturbanceInput in = against_prediction(90.0, 90.0, 0.5);
  EXPECT_FALSE(det.update(in).disturbed);
  // 0.8 deg more per footfall: 0.8 deg/s never fires the rate criterion; past 3 deg this does.
  int first_flag = -1;
  for (int k = 1; k <= 8 && first_flag < 0; ++k) {
    in.mag_heading_rad = (90.0 + 0.8 * k) * kDeg;
    const auto r = det.update(in);
    EXPECT_FALSE(r.turn_rate || r.field_strength || r.dip);
    if (r.heading) first_flag = k;
  }
  EXPECT_EQ(first_flag, 4);
  // The limit widens with the prediction's own uncertainty (3 sigma).
  in.predicted_variance_rad2 = std::pow(2.0 * kDeg, 2);
  in.mag_heading_rad = 95.0 * kDeg;
  EXPECT_FALSE(det.update(in).heading);
}

// After a long disturbance the prediction itself has drifted: a clean field steadily 30 deg
// off it is believed again after relock_measurements readings, not flagged forever.
TEST(MagDisturbance, SteadyOffsetToADriftedPredictionRelocks) {
  DisturbanceDetector det = with_igrf_reference();
  DisturbanceInput in = against_prediction(120.0, 90.0, 1.0);
  const auto n = det.params().relock_measurements;
  for (std::uint32_t k = 1; k < n; ++k) EXPECT_TRUE(det.update(in).heading) << k;
  const auto r = det.update(in);
  EXPECT_TRUE(r.relock);
  EXPECT_FALSE(r.disturbed);
  EXPECT_EQ(det.statistics().relocks, 1u);
  // An offset that keeps moving (a varying disturbance) never relocks.
  DisturbanceDetector moving = with_igrf_reference();
  for (std::uint32_t k = 0; k < 3 * n; ++k) {
    in.mag_heading_rad = (120.0 + (k % 2 ? 4.0 : -4.0)) * kDeg;
    EXPECT_FALSE(moving.update(in).relock);
  }
}
