// The magnetometer heading module as a whole (plugins/magnetometer, the class behind the
// plugin): background calibration at a full turn, true heading with the declination, the
// calibration file across walks, the handover rules, and disturbances keeping the filter out.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "pdrnav/config/config_node.hpp"
#include "pdrnav/magnetometer/calibration_store.hpp"
#include "pdrnav/magnetometer/calibration_turn_detector.hpp"
#include "pdrnav/magnetometer/magnetometer_heading_module.hpp"
#include "pdrnav/sdk/angles.hpp"

using namespace pdrnav::magnetometer;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
using pdrnav::angles::wrap_pi;

// A site like the trail scenario's: F 45.7 uT, I 58 deg, declination 11 deg east.
ReferenceField site() {
  ReferenceField r;
  r.total_uT = 45.7;
  r.inclination_rad = 58.0 * kDeg;
  r.horizontal_uT = r.total_uT * std::cos(r.inclination_rad);
  r.declination_rad = 11.0 * kDeg;
  return r;
}

// Footfalls of a walker with a distorted magnetometer (m = G b + h in the body frame) on
// level ground: a calibration circle of `circle` footfalls, then straight legs and corners.
struct Walker {
  ReferenceField ref = site();
  Eigen::Matrix3d G = (Eigen::Matrix3d() << 1.04, 0.03, 0.01, 0.03, 0.97, -0.02, 0.01, -0.02, 1.01).finished();
  Eigen::Vector3d h{8.0, -5.0, 3.0};
  double true_heading = 30.0 * kDeg;  // compass
  double t = 10.0;
  std::mt19937 rng{7};
  double noise_uT = 0.05;
  Eigen::Vector3d anomaly_uT = Eigen::Vector3d::Zero();  // ENU, added to the Earth's field
  // A host that passes the stance's readings with the PDR attitude, and that attitude tilted by
  // the accel bias error the PDR filter has not learnt (levelling_offset.hpp: phi x z = R db / g).
  bool navigated = false;
  Eigen::Vector3d accel_bias_true = Eigen::Vector3d::Zero(), accel_bias_estimate = Eigen::Vector3d::Zero();

  ModuleInput step(double turn_rad) {
    std::normal_distribution<double> n(0.0, 1.0);
    true_heading += turn_rad;
    t += 1.0;
    // ENU field: magnetic north is `declination` east of true north.
    const double hz = ref.horizontal_uT, d = ref.declination_rad;
    Eigen::Vector3d b_enu(hz * std::sin(d), hz * std::cos(d), -ref.total_uT * std::sin(ref.inclination_rad));
    b_enu += anomaly_uT;
    // Body x along the compass heading: yaw (ENU, counter-clockwise from east) = pi/2 - heading.
    const Eigen::Matrix3d R = Eigen::AngleAxisd(std::numbers::pi / 2 - true_heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    ModuleInput in;
    in.t = t;
    in.dt_s = 1.0;
    in.pdr_heading_increment_rad = turn_rad;
    in.has_mag = true;
    auto reading = [&] {
      return Eigen::Vector3d(G * (R.transpose() * b_enu) + h + noise_uT * Eigen::Vector3d(n(rng), n(rng), n(rng)));
    };
    in.mag_body_uT = reading();
    if (!navigated) return in;
    const Eigen::Vector3d v = R * (accel_bias_true - accel_bias_estimate) / 9.80665;
    const Eigen::Vector3d phi(-v.y(), v.x(), 0.0);
    const Eigen::Matrix3d tilt_error =
        phi.norm() > 0.0 ? Eigen::AngleAxisd(phi.norm(), -phi.normalized()).toRotationMatrix() : Eigen::Matrix3d::Identity();
    const Eigen::Quaterniond attitude(tilt_error * R);
    in.footfall_attitude = attitude;
    in.accel_bias_mps2 = accel_bias_estimate;
    for (int k = 0; k < 4; ++k)
      in.stance_readings.push_back({reading(), attitude});
    return in;
  }
};

MagnetometerHeadingModule make(const ModuleParams& p, std::vector<std::string>* log = nullptr) {
  return MagnetometerHeadingModule(p, site(), [log](bool, const std::string& line) {
    if (log) log->push_back(line);
  });
}

}  // namespace

TEST(MagTurnDetector, FindsTheLatestFullTurnAndRetriesHalfATurnLater) {
  CalibrationTurnDetector det;  // 340 deg, 120 s, 12 points
  int ready_at = -1;
  for (int k = 0; k < 30 && ready_at < 0; ++k)
    if (det.add(k, 22.5 * kDeg, {{Eigen::Vector3d(k, 0, 0), Tilt{}, Eigen::Vector3d::Zero()}})) ready_at = k;
  // Headings 22.5, 45, ...: 340 deg between two readings first at k = 16 (382.5 against
  // 22.5 at k = 0), and k = 0 is the latest start that far back: 17 points.
  EXPECT_EQ(ready_at, 16);
  EXPECT_EQ(det.turn().size(), 17u);
  det.consume(false);  // rejected: k 8..16 stay, a turn from k = 8 (202.5) is complete at 562.5
  int again = -1;
  for (int k = 17; k < 40 && again < 0; ++k)
    if (det.add(k, 22.5 * kDeg, {{Eigen::Vector3d(k, 0, 0), Tilt{}, Eigen::Vector3d::Zero()}})) again = k;
  EXPECT_EQ(again, 24);
  // Too slow: a full turn spread over 200 s never counts.
  CalibrationTurnDetector slow;
  for (int k = 0; k < 200; ++k) EXPECT_FALSE(slow.add(k, 1.8 * kDeg, {{Eigen::Vector3d(k, 0, 0), Tilt{}, Eigen::Vector3d::Zero()}}));
}

TEST(MagTurnDetector, AStraightEndsATurnInProgress) {
  // 330 deg of circle, then a straight whose drift (0.5 deg a footfall) would make up the
  // rest: a "turn" of the circle and 20 footfalls of other places. Without the straight's
  // reset it counts once the drift brings it to 340 deg.
  auto turn_with_straight = [](std::size_t straight_footfalls) {
    TurnDetectorParams p;
    p.straight_footfalls = straight_footfalls;
    CalibrationTurnDetector det(p);
    int k = 0;
    for (; k < 16; ++k)
      EXPECT_FALSE(det.add(k, (k ? 22.0 : 0.0) * kDeg, {{Eigen::Vector3d(k, 0, 0), Tilt{}, Eigen::Vector3d::Zero()}}));
    for (; k < 60; ++k)
      if (det.add(k, 0.5 * kDeg, {{Eigen::Vector3d(k, 0, 0), Tilt{}, Eigen::Vector3d::Zero()}})) return k;
    return -1;
  };
  EXPECT_EQ(turn_with_straight(0), 35);  // switched off: 330 + 20 x 0.5 = 340 deg
  EXPECT_EQ(turn_with_straight(8), -1);
}

TEST(MagModule, CalibratesAtTheCircleThenGivesTrueHeading) {
  std::vector<std::string> log;
  auto m = make({}, &log);
  Walker w;
  EXPECT_FALSE(m.calibrated());
  const auto before = m.on_footfall(w.step(0.0));
  EXPECT_TRUE(before.calibrating);
  EXPECT_FALSE(before.has_heading);  // uncalibrated readings do not steer by default
  for (int k = 0; k < 17; ++k) m.on_footfall(w.step(22.5 * kDeg));  // the circle
  ASSERT_TRUE(m.calibrated()) << (log.empty() ? "" : log.back());
  EXPECT_EQ(m.statistics().calibrations_accepted, 1u);
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    const auto out = m.on_footfall(w.step(k % 25 == 24 ? 90.0 * kDeg : 0.0));
    ASSERT_TRUE(out.has_heading);
    EXPECT_FALSE(out.disturbed) << k;
    worst = std::max(worst, std::abs(wrap_pi(out.heading_rad - w.true_heading)));
  }
  std::printf("[ figures  ] module heading error after calibration: max %.3f deg\n", worst / kDeg);
  EXPECT_LT(worst, 1.0 * kDeg);  // true north: the 11-deg declination is applied
}

// An accel bias error of 0.1 m/s^2 tilts the PDR attitude by 10 mrad; levelling then leaks the
// vertical field (1.6 H at 58 deg dip) into the horizontal: about 1 deg of heading error that
// turns with the walker. The circle's centre in the heading frame measures it, and later
// footfalls follow the filter's bias estimate as it learns half of the error mid-walk.
TEST(MagModule, LevellingOffsetRemovesTheTiltOfAnUnlearntAccelBias) {
  auto worst_heading_error = [](bool levelling) {
    ModuleParams p;
    p.levelling.enabled = levelling;
    auto m = make(p);
    Walker w;
    w.navigated = true;
    w.accel_bias_true = {0.10, -0.04, 0.02};
    for (int k = 0; k < 17; ++k) m.on_footfall(w.step(22.5 * kDeg));
    EXPECT_TRUE(m.calibrated());
    double worst = 0.0;
    for (int k = 0; k < 400; ++k) {
      if (k == 200) w.accel_bias_estimate = {0.05, -0.02, 0.0};
      const auto out = m.on_footfall(w.step(k % 25 == 24 ? 90.0 * kDeg : 0.0));
      // Judged once the filter has settled on a leg (its readings, not its gyro memory).
      if (k % 25 >= 15) worst = std::max(worst, std::abs(wrap_pi(out.heading_rad - w.true_heading)));
    }
    return worst / kDeg;
  };
  const double with = worst_heading_error(true), without = worst_heading_error(false);
  std::printf("[ figures  ] heading error with an unlearnt accel bias: max %.3f deg with the levelling offset, %.3f "
              "deg without\n",
              with, without);
  EXPECT_GT(without, 0.7);
  EXPECT_LT(with, 0.25);
}

// The fit alone: a clean circle gives the accel error back; a circle bent by a disturbance, or
// an offset no bias error could make, is refused and leaves the previous offset in place.
TEST(LevellingOffset, MeasuresTheAccelErrorAndRefusesWhatIsNoCircleOrNoBias) {
  const double h = 24.0, z = 38.8, g = 9.80665;
  auto turn = [&](const Eigen::Vector2d& e, double bump_uT) {
    std::vector<LevelledReading> r;
    for (int k = 0; k < 16; ++k) {
      const double psi = k * 22.5 * kDeg;
      const Eigen::Vector2d c = h * Eigen::Vector2d(std::cos(psi), std::sin(psi)) + (z / g) * e;
      r.push_back({Eigen::Vector3d(c.x() + (k < 4 ? bump_uT : 0.0), c.y(), -z), {}, Eigen::Vector3d::Zero()});
    }
    return r;
  };
  LevellingOffset fit;
  EXPECT_FALSE(fit.fitted());
  EXPECT_EQ(fit.fit(turn({0.05, -0.02}, 0.0)), "");
  EXPECT_NEAR(fit.accel_error_mps2().x(), 0.05, 1e-9);
  EXPECT_NEAR(fit.accel_error_mps2().y(), -0.02, 1e-9);
  // The leak of the same error at a later footfall, where the filter has learnt 0.03 of x.
  const Eigen::Vector2d later = fit.offset_uT({h, 0.0, -z}, {}, {0.03, 0.0, 0.0});
  EXPECT_NEAR(later.x(), z / g * 0.02, 1e-9);
  EXPECT_NEAR(later.y(), z / g * -0.02, 1e-9);
  EXPECT_NE(fit.fit(turn({0.0, 0.0}, 5.0)).find("circle residual"), std::string::npos);
  EXPECT_NE(fit.fit(turn({0.3, 0.0}, 0.0)).find("accel error"), std::string::npos);
  EXPECT_NEAR(fit.accel_error_mps2().x(), 0.05, 1e-9);  // the refused turns changed nothing
}

TEST(MagModule, CalibrationFileCarriesOverToTheNextWalk) {
  const std::string file = ::testing::TempDir() + "/pdrnav_mag_module_" + std::to_string(::getpid()) + ".yaml";
  std::remove(file.c_str());
  ModuleParams p;
  p.calibration_file = file;
  {
    std::vector<std::string> log;
    auto first = make(p, &log);
    ASSERT_FALSE(log.empty());
    EXPECT_NE(log.front().find("missing"), std::string::npos) << log.front();
    Walker w;
    for (int k = 0; k < 18; ++k) first.on_footfall(w.step(22.5 * kDeg));
    ASSERT_TRUE(first.calibrated());
  }
  const LoadResult saved = load_calibration(file);
  ASSERT_TRUE(saved.ok()) << saved.message;
  EXPECT_FALSE(saved.value->origin.levelled_input);  // applied in the body frame
  ASSERT_TRUE(saved.value->origin.site.has_value());
  // The next walk heads off at once, without a circle, from its very first footfall.
  auto next = make(p);
  EXPECT_TRUE(next.calibrated());
  Walker w;
  w.true_heading = 200.0 * kDeg;
  const auto out = next.on_footfall(w.step(0.0));
  ASSERT_TRUE(out.has_heading);
  EXPECT_LT(std::abs(wrap_pi(out.heading_rad - w.true_heading)), 1.0 * kDeg);
  std::remove(file.c_str());
}

TEST(MagModule, CorruptCalibrationFileWarnsAndStartsUncalibrated) {
  const std::string file = ::testing::TempDir() + "/pdrnav_mag_corrupt_" + std::to_string(::getpid()) + ".yaml";
  { std::ofstream(file) << "format: pdrnav-magnetometer-calibration\nversion: 1\nhard_iron_uT: [1, 2\n"; }
  ModuleParams p;
  p.calibration_file = file;
  std::vector<std::string> log;
  auto m = make(p, &log);
  EXPECT_FALSE(m.calibrated());
  ASSERT_FALSE(log.empty());
  EXPECT_NE(log.front().find(file), std::string::npos) << log.front();
  std::remove(file.c_str());
}

TEST(MagModule, RelativeSeedIsIgnoredAbsoluteSeedIsKept) {
  ModuleParams p;
  auto cal = make(p);
  Walker w;
  for (int k = 0; k < 18; ++k) cal.on_footfall(w.step(22.5 * kDeg));
  ASSERT_TRUE(cal.calibrated());
  const MagnetometerCalibration c = *cal.calibration();
  const std::string file = ::testing::TempDir() + "/pdrnav_mag_seed_" + std::to_string(::getpid()) + ".yaml";
  save_calibration(file, {c, {}});
  p.calibration_file = file;
  // A relative host heading (the PDR's conventional 0) is no prior: the magnetometer wins.
  auto rel = make(p);
  rel.seed(0.0, std::pow(0.1 * kDeg, 2));
  ModuleInput in = w.step(0.0);
  in.fused_absolute = false;
  auto out = rel.on_footfall(in);
  ASSERT_TRUE(out.has_heading);
  EXPECT_LT(std::abs(wrap_pi(out.heading_rad - w.true_heading)), 1.0 * kDeg);
  // An absolute one is the handover: a confident seed 2 deg off is kept, and then blended.
  auto abs_seed = make(p);
  abs_seed.seed(w.true_heading + 2.0 * kDeg, std::pow(0.2 * kDeg, 2));
  in = w.step(0.0);
  out = abs_seed.on_footfall(in);
  EXPECT_GT(wrap_pi(out.heading_rad - w.true_heading), 1.0 * kDeg);
  // The host seeds with the fused heading at the footfall it passes next, that stride's turn
  // included: a handover in a turn must not add the turn twice (it did: 24 deg at the end of
  // a calibration circle, held for four footfalls by the consistency check).
  auto in_turn = make(p);
  in = w.step(30.0 * kDeg);
  in_turn.seed(w.true_heading + 2.0 * kDeg, std::pow(0.2 * kDeg, 2));
  out = in_turn.on_footfall(in);
  ASSERT_TRUE(out.has_heading);
  EXPECT_NEAR(wrap_pi(out.heading_rad - w.true_heading) / kDeg, 2.0, 1.0);
  EXPECT_FALSE(out.disturbed);
  std::remove(file.c_str());
}

TEST(MagModule, DisturbanceKeepsTheFilterOnTheGyros) {
  auto m = make({});
  Walker w;
  for (int k = 0; k < 18; ++k) m.on_footfall(w.step(22.5 * kDeg));
  for (int k = 0; k < 20; ++k) m.on_footfall(w.step(0.0));
  ASSERT_TRUE(m.calibrated());
  // A car beside the path: 12 uT east for 5 footfalls would swing the compass ~25 deg.
  w.anomaly_uT = Eigen::Vector3d(12.0, 0.0, 0.0);
  std::size_t flagged = 0;
  double worst = 0.0;
  for (int k = 0; k < 5; ++k) {
    const auto out = m.on_footfall(w.step(0.0));
    flagged += out.disturbed;
    worst = std::max(worst, std::abs(wrap_pi(out.heading_rad - w.true_heading)));
  }
  EXPECT_EQ(flagged, 5u);
  EXPECT_LT(worst, 0.5 * kDeg);
  w.anomaly_uT.setZero();
  m.on_footfall(w.step(0.0));  // held
  EXPECT_FALSE(m.on_footfall(w.step(0.0)).disturbed);
}

// config/outdoor-trail.yaml spells out the module's tuning for people to read and change:
// it must say what the code does by default, so the document cannot drift from the code.
TEST(MagModule, OutdoorTrailConfigStatesTheDefaults) {
  const auto root = pdrnav::ConfigNode::load_file(std::string(PDRNAV_CONFIG_DIR) + "/outdoor-trail.yaml");
  const auto params = root.child("aiding").child("instances").child("mag").child("params");
  const ModuleParams d;
  const auto cal = params.child("calibration"), dist = params.child("disturbance"), filt = params.child("filter");
  EXPECT_EQ(params.boolean("background_calibration", !d.background_calibration), d.background_calibration);
  EXPECT_EQ(params.boolean("levelling_offset", !d.levelling.enabled), d.levelling.enabled);
  EXPECT_EQ(static_cast<std::size_t>(cal.number("min_points", 0)), d.gates.min_points);
  EXPECT_DOUBLE_EQ(cal.number("max_azimuth_gap_deg", 0), d.gates.max_azimuth_gap_deg);
  EXPECT_DOUBLE_EQ(cal.number("max_residual_rms_uT", 0), d.gates.max_residual_rms_uT);
  EXPECT_DOUBLE_EQ(cal.number("max_outlier_fraction", 0), d.gates.max_outlier_fraction);
  EXPECT_DOUBLE_EQ(cal.number("max_radius_deviation_fraction", 0), d.gates.max_radius_deviation_fraction);
  EXPECT_DOUBLE_EQ(cal.number("max_turn_duration_s", 0), d.turn.max_duration_s);
  EXPECT_DOUBLE_EQ(cal.number("turn_deg", 0), d.turn.turn_deg);
  EXPECT_EQ(static_cast<std::size_t>(cal.number("straight_footfalls", 0)), d.turn.straight_footfalls);
  EXPECT_DOUBLE_EQ(cal.number("straight_turn_deg", 0), d.turn.straight_turn_deg);
  EXPECT_DOUBLE_EQ(dist.number("field_threshold_pct", 0) / 100.0, d.disturbance.field_strength_threshold_fraction);
  EXPECT_DOUBLE_EQ(dist.number("dip_threshold_deg", 0), d.disturbance.dip_threshold_deg);
  EXPECT_DOUBLE_EQ(dist.number("turn_rate_threshold_deg_s", 0), d.disturbance.turn_rate_threshold_deg_s);
  EXPECT_EQ(static_cast<std::uint32_t>(dist.number("hold_measurements", 0)), d.disturbance.hold_measurements);
  EXPECT_DOUBLE_EQ(dist.number("heading_consistency_deg", 0), d.disturbance.heading_consistency_deg);
  EXPECT_EQ(static_cast<std::uint32_t>(dist.number("relock_measurements", 0)), d.disturbance.relock_measurements);
  EXPECT_DOUBLE_EQ(filt.number("mag_heading_sigma_deg", 0), d.filter.mag_heading_sigma_deg);
  EXPECT_DOUBLE_EQ(filt.number("heading_process_noise_deg2_s", 0), d.filter.heading_process_noise_deg2_s);
  EXPECT_DOUBLE_EQ(filt.number("bias_prior_sigma_deg_s", 0), d.filter.bias_prior_sigma_deg_s);
  EXPECT_DOUBLE_EQ(filt.number("bias_random_walk_deg_s_sqrt_s", 0), d.filter.bias_random_walk_deg_s_sqrt_s);
  EXPECT_DOUBLE_EQ(filt.number("turn_noise_pct", 0) / 100.0, d.filter.turn_noise_fraction);
}

// A stop after a disturbed stretch: the PDR filter's rest correction removes the drift it
// gathered since the start; the module takes the share of it that accrued since its last
// magnetometer reading (the rest the magnetometer had already held off).
TEST(MagModule, RestCorrectionIsSharedByTimeSinceTheLastReading) {
  auto m = make({});
  Walker w;
  const double drift = 0.1 * kDeg;  // the PDR heading gains this per 1-s footfall
  double pdr_error = 0.0;
  auto step = [&](double turn) {
    ModuleInput in = w.step(turn);
    in.pdr_heading_increment_rad += drift;
    pdr_error += drift;
    return in;
  };
  for (int k = 0; k < 18; ++k) m.on_footfall(step(22.5 * kDeg));
  for (int k = 0; k < 42; ++k) m.on_footfall(step(0.0));  // 60 s of readings
  ASSERT_TRUE(m.calibrated());
  w.anomaly_uT = Eigen::Vector3d(0.0, 0.0, 15.0);  // 40 s beside steel: the gyros alone
  for (int k = 0; k < 40; ++k) EXPECT_TRUE(m.on_footfall(step(0.0)).disturbed);
  ModuleInput stop = step(0.0);
  // The PDR's rest correction takes out all of its drift since the start (t = 10).
  stop.rest_heading_correction_rad = -pdr_error;
  const auto out = m.on_footfall(stop);
  EXPECT_TRUE(out.disturbed);
  // Without the share the filter would be ~4 deg off (40 s x 0.1 deg/s, less what its bias
  // estimate caught); with it, within the bias estimate's own error.
  std::printf("[ figures  ] heading error after the stop: %.2f deg\n", wrap_pi(out.heading_rad - w.true_heading) / kDeg);
  EXPECT_LT(std::abs(wrap_pi(out.heading_rad - w.true_heading)), 1.0 * kDeg);
}

// Issue 9: a saved calibration is replaced only by a better fit, or when a turn shows it
// wrong (the boot's iron changed); a worse fit of the same iron leaves the file as it was.
TEST(MagModule, SavedCalibrationIsReplacedOnlyByABetterFitOrWhenShownWrong) {
  const std::string file = ::testing::TempDir() + "/pdrnav_mag_keep_" + std::to_string(::getpid()) + ".yaml";
  std::remove(file.c_str());
  ModuleParams p;
  p.calibration_file = file;
  auto slurp = [&] {
    std::ifstream in(file);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  // One walk: a circle of 18 footfalls; returns the module's log.
  auto walk = [&](double noise_uT, const Eigen::Vector3d& hard_iron) {
    std::vector<std::string> log;
    auto m = make(p, &log);
    Walker w;
    w.noise_uT = noise_uT;
    w.h = hard_iron;
    for (int k = 0; k < 18; ++k) m.on_footfall(w.step(22.5 * kDeg));
    EXPECT_TRUE(m.calibrated());
    return log;
  };
  auto said = [](const std::vector<std::string>& log, const std::string& what) {
    for (const auto& l : log)
      if (l.find(what) != std::string::npos) return true;
    return false;
  };
  const Eigen::Vector3d h{8.0, -5.0, 3.0};
  walk(0.2, h);
  const std::string first = slurp();
  ASSERT_FALSE(first.empty());
  const double q_first = load_calibration(file).value->calibration.heading_sigma_rad();

  // A noisier turn of the same boot fits worse: kept, the file untouched.
  const auto noisy = walk(0.5, h);
  EXPECT_TRUE(said(noisy, "kept the current one")) << noisy.back();
  EXPECT_EQ(slurp(), first);

  // A cleaner turn fits better: it replaces the saved one.
  const auto clean = walk(0.05, h);
  EXPECT_TRUE(said(clean, "better than the current one")) << clean.back();
  const LoadResult better = load_calibration(file);
  ASSERT_TRUE(better.ok());
  EXPECT_LT(better.value->calibration.heading_sigma_rad(), q_first);
  EXPECT_EQ(better.value->calibration.stats.footfalls, 17u);  // the turn's footfalls are in the file

  // The iron moved by 6 uT (a re-mounted unit): the saved fit explains the new turn far
  // worse than a fresh fit, even a noisier one, and is replaced.
  const Eigen::Vector3d moved = h + Eigen::Vector3d(6.0, 0.0, 0.0);
  const auto remounted = walk(0.2, moved);
  EXPECT_TRUE(said(remounted, "is off on this turn")) << remounted.back();
  const LoadResult now = load_calibration(file);
  ASSERT_TRUE(now.ok());
  const Eigen::Vector2d before_iron = better.value->calibration.hard_iron_uT;
  EXPECT_GT((now.value->calibration.hard_iron_uT - before_iron).norm(), 4.0);
  std::remove(file.c_str());
}

// Issue 10: an intact file (good checksum) with values no magnetometer can have used to be
// "loaded", and then every heading was NaN. It is refused like a missing one, with a warning
// naming the file and the reason, and the module calibrates afresh at the next circle.
TEST(MagModule, ImplausibleCalibrationFileIsIgnoredAndTheModuleCalibratesAfresh) {
  ModuleParams p;
  auto cal = make(p);
  Walker w;
  for (int k = 0; k < 18; ++k) cal.on_footfall(w.step(22.5 * kDeg));
  ASSERT_TRUE(cal.calibrated());
  const std::string file = ::testing::TempDir() + "/pdrnav_mag_implausible_" + std::to_string(::getpid()) + ".yaml";
  for (int variant = 0; variant < 3; ++variant) {
    MagnetometerCalibration c = *cal.calibration();
    std::string reason;
    if (variant == 0) c.hard_iron_uT = {1e30, 0.0}, reason = "hard_iron_uT";
    if (variant == 1) c.soft_iron_correction.setZero(), reason = "soft_iron_correction";
    if (variant == 2) c.field_radius_uT = 0.0, reason = "field_radius_uT";
    save_calibration(file, {c, {}});
    p.calibration_file = file;
    std::vector<std::string> log;
    auto m = make(p, &log);
    EXPECT_FALSE(m.calibrated()) << reason;
    ASSERT_FALSE(log.empty());
    EXPECT_NE(log.front().find(file + ": implausible calibration: " + reason), std::string::npos) << log.front();
    Walker again;
    for (int k = 0; k < 18; ++k) m.on_footfall(again.step(22.5 * kDeg));
    ASSERT_TRUE(m.calibrated()) << reason;
    const auto out = m.on_footfall(again.step(0.0));
    ASSERT_TRUE(out.has_heading) << reason;
    EXPECT_LT(std::abs(wrap_pi(out.heading_rad - again.true_heading)), 1.0 * kDeg) << reason;
  }
  std::remove(file.c_str());
}
