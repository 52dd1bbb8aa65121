// Magnetometer calibration (paper section 3): plane fit, robust tilted-ellipse fit, heading
// (Eq. 1) and the acceptance gates, on synthetic level turns with known hard iron, non-
// diagonal soft iron, misalignment, noise and outliers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "pdrnav/magnetometer/calibration_gates.hpp"
#include "pdrnav/magnetometer/magnetometer_calibration.hpp"
#include "pdrnav/sdk/angles.hpp"
#include "pdrnav/sim/magnetometer_model.hpp"

using namespace pdrnav::magnetometer;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

Eigen::Matrix3d rot_zyx(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

using pdrnav::angles::wrap_pi;

// m = A S b + h + noise, as in the simulator's MagnetometerModel.
struct Magnetometer {
  Eigen::Matrix3d A = rot_zyx(0.3 * kDeg, -1.5 * kDeg, 2.0 * kDeg);
  Eigen::Matrix3d S = (Eigen::Matrix3d() << 1.04, 0.02, 0.01, 0.02, 0.97, 0.015, 0.01, 0.015, 1.02).finished();
  Eigen::Vector3d h{12.0, -7.0, 5.0};
  Eigen::Vector3d field_enu{0.0, 20.0, -45.0};  // magnetic north = grid north; dip ~66 deg
  double noise_uT = 0.3;

  Eigen::Vector3d measure(const Eigen::Matrix3d& r_nb, std::mt19937_64& rng) const {
    std::normal_distribution<double> g(0.0, noise_uT);
    return A * S * (r_nb.transpose() * field_enu) + h + Eigen::Vector3d(g(rng), g(rng), g(rng));
  }

  // What the 2-D calibration can recover, in the true levelled frame.
  Eigen::Matrix3d levelling() const {
    Eigen::Vector3d n = (A * S).inverse().transpose() * Eigen::Vector3d::UnitZ();
    n.normalize();
    if (n.z() < 0) n = -n;
    return rotation_normal_to_z(n);
  }
  Eigen::Vector2d centre() const {
    return (levelling() * (h + A * S * Eigen::Vector3d(0, 0, field_enu.z()))).head<2>();
  }
  // Symmetric correction (K K^T)^(-1/2), K the 2-D map of the horizontal field; det 1.
  Eigen::Matrix2d correction() const {
    const Eigen::Matrix2d k = (levelling() * A * S).topLeftCorner<2, 2>();
    Eigen::Matrix2d c = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(k * k.transpose()).operatorInverseSqrt();
    return c / std::sqrt(c.determinant());
  }
};

struct TurnOptions {
  std::size_t points = 2000;
  double outlier_fraction = 0.0;
  bool one_sided = false;  // outliers all pushed the same way (a nearby steel object)
  double turn_deg = 360.0;
  std::uint64_t seed = 1;
};

// A level turn; outliers are disturbances of 3-20 uT in random directions.
std::vector<Eigen::Vector3d> level_turn(const Magnetometer& mag, const TurnOptions& o) {
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Eigen::Vector3d> m;
  for (std::size_t i = 0; i < o.points; ++i) {
    const double yaw = o.turn_deg * kDeg * static_cast<double>(i) / static_cast<double>(o.points);
    Eigen::Vector3d v = mag.measure(rot_zyx(yaw, 0, 0), rng);
    if (u(rng) < o.outlier_fraction) {
      const Eigen::Vector3d dir = o.one_sided ? Eigen::Vector3d(1.0, 0.5, 0.2) : Eigen::Vector3d(g(rng), g(rng), g(rng));
      v += (3.0 + 17.0 * u(rng)) * dir.normalized();
    }
    m.push_back(v);
  }
  return m;
}

struct Errors {
  double hard_iron_uT, soft_iron_rel, heading_rms_deg, heading_mean_deg, heading_rms_noisy_deg;
};

// Heading over random yaw with roll/pitch within +-8 deg (the foot at a footfall), using the
// accelerometer's (exact) tilt: noise-free (the calibration's error) and with sensor noise.
Errors errors(const Magnetometer& mag, const CalibrationResult& r) {
  const MagnetometerCalibration& c = r.calibration;
  Errors e{};
  e.hard_iron_uT = (c.hard_iron_uT - mag.centre()).norm();
  const Eigen::Matrix2d est = c.soft_iron_correction / std::sqrt(c.soft_iron_correction.determinant());
  e.soft_iron_rel = (est - mag.correction()).norm() / mag.correction().norm();
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Magnetometer quiet = mag;
  quiet.noise_uT = 0.0;
  double ss = 0.0, ssn = 0.0, sum = 0.0;
  const int n = 1000;
  for (int i = 0; i < n; ++i) {
    const double yaw = kPi * u(rng), pitch = 8.0 * kDeg * u(rng), roll = 8.0 * kDeg * u(rng);
    const Eigen::Matrix3d r_nb = rot_zyx(yaw, pitch, roll);
    const Tilt tilt = tilt_from_specific_force(r_nb.transpose() * Eigen::Vector3d(0, 0, 9.81));
    const double truth = kPi / 2.0 - yaw;  // compass heading = 90 deg - ENU yaw
    const double d = wrap_pi(heading_rad(c.apply(quiet.measure(r_nb, rng)), tilt) - truth);
    const double dn = wrap_pi(heading_rad(c.apply(mag.measure(r_nb, rng)), tilt) - truth);
    ss += d * d;
    sum += d;
    ssn += dn * dn;
  }
  e.heading_rms_deg = std::sqrt(ss / n) / kDeg;
  e.heading_mean_deg = sum / n / kDeg;
  e.heading_rms_noisy_deg = std::sqrt(ssn / n) / kDeg;
  return e;
}

CalibratorOptions options(const Magnetometer& mag) {
  CalibratorOptions o;
  o.plane.noise_uT = o.ellipse.noise_uT = mag.noise_uT;
  o.reference_vertical_uT = mag.field_enu.z();  // IGRF's vertical component, when known
  return o;
}

void report(const char* what, const Errors& e, const CalibrationResult& r) {
  std::printf("[%s] hard iron error %.4f uT, soft iron error %.3f %%, heading RMS %.3f deg (mean %.3f; "
              "with noise %.3f deg), outliers %.1f %%, %d solver iterations\n",
              what, e.hard_iron_uT, 100.0 * e.soft_iron_rel, e.heading_rms_deg, e.heading_mean_deg, e.heading_rms_noisy_deg,
              100.0 * r.calibration.stats.outlier_fraction, r.calibration.stats.solver_iterations);
}

}  // namespace

TEST(MagCalibration, HeadingFollowsConventions) {
  // FLU body, level: facing north the field is along +x, facing east along +y (left = north).
  EXPECT_NEAR(level_heading_rad({20, 0}), 0.0, 1e-12);
  EXPECT_NEAR(level_heading_rad({0, 20}), kPi / 2, 1e-12);
  EXPECT_NEAR(level_heading_rad({0, -20}), 3 * kPi / 2, 1e-12);
  const Tilt t = tilt_from_specific_force(rot_zyx(0.7, 0.1, -0.2).transpose() * Eigen::Vector3d(0, 0, 9.81));
  EXPECT_NEAR(t.roll_rad, -0.2, 1e-12);
  EXPECT_NEAR(t.pitch_rad, 0.1, 1e-12);
}

TEST(MagCalibration, PlaneFitRecoversTheTiltOfTheTurn) {
  const Magnetometer mag;
  const auto m = level_turn(mag, {});
  const PlaneFit p = PlaneFitter({.noise_uT = 0.3}).fit(m);
  const Eigen::Vector3d n_true = mag.levelling().transpose() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::acos(std::min(1.0, p.normal.dot(n_true))), 0.1 * kDeg);  // ~0.03 deg expected
  EXPECT_NEAR((p.rotation * p.normal - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);  // Eqs. 4-5
  EXPECT_NEAR(p.robust_sigma_uT, 0.3, 0.03);
}

TEST(MagCalibration, RecoversHardAndSoftIronAndHeading) {
  const Magnetometer mag;
  const CalibrationResult r = MagnetometerCalibrator(options(mag)).calibrate(level_turn(mag, {}));
  const Errors e = errors(mag, r);
  report("clean", e, r);
  EXPECT_TRUE(r.ellipse.converged) << r.ellipse.message;
  EXPECT_LT(e.hard_iron_uT, 0.5);
  EXPECT_LT(e.soft_iron_rel, 0.01);
  EXPECT_LT(e.heading_rms_deg, 1.0);
  EXPECT_NEAR(r.calibration.field_radius_uT, 20.0, 1.0);
  const GateVerdict v = check_calibration(r.calibration, {.reference_horizontal_uT = 20.0});
  EXPECT_TRUE(v.accepted()) << v.summary();
}

TEST(MagCalibration, TwentyPercentOutliersStayWithinTwiceTheBounds) {
  const Magnetometer mag;
  for (const bool one_sided : {false, true}) {
    SCOPED_TRACE(one_sided ? "one-sided outliers" : "isotropic outliers");
    const auto m = level_turn(mag, {.outlier_fraction = 0.2, .one_sided = one_sided, .seed = 7});
    const CalibrationResult r = MagnetometerCalibrator(options(mag)).calibrate(m);
    const Errors e = errors(mag, r);
    report(one_sided ? "20% one-sided outliers, robust" : "20% isotropic outliers, robust", e, r);
    EXPECT_LT(e.hard_iron_uT, 1.0);
    EXPECT_LT(e.soft_iron_rel, 0.02);
    EXPECT_LT(e.heading_rms_deg, 2.0);
    EXPECT_NEAR(r.calibration.stats.outlier_fraction, 0.2, 0.05);
    const GateVerdict v = check_calibration(r.calibration);
    EXPECT_TRUE(v.accepted()) << v.summary();

    // The paper's plain least squares (3.3) on the same data, for comparison.
    CalibratorOptions plain = options(mag);
    plain.ellipse.robust = false;
    const CalibrationResult rp = MagnetometerCalibrator(plain).calibrate(m);
    const Errors ep = errors(mag, rp);
    report(one_sided ? "20% one-sided outliers, plain LS" : "20% isotropic outliers, plain LS", ep, rp);
    EXPECT_GT(ep.soft_iron_rel, 5.0 * e.soft_iron_rel);
  }
}

// The simulator's model (random hard/soft iron and misalignment, as written to meta.json):
// the calibration recovers what its true parameters predict.
TEST(MagCalibration, RecoversTheSimulatorsMagnetometerModel) {
  pdrnav::sim::MagnetometerModel model(pdrnav::sim::MagnetometerParameters{}, 42);
  Magnetometer truth;
  truth.A = model.misalignment();
  truth.S = model.soft_iron();
  truth.h = model.hard_iron_uT();
  std::vector<Eigen::Vector3d> m;
  for (int i = 0; i < 2000; ++i) {
    const double yaw = 2.0 * kPi * i / 2000.0;
    m.push_back(model.apply(rot_zyx(yaw, 0, 0).transpose() * truth.field_enu));
  }
  const CalibrationResult r = MagnetometerCalibrator(options(truth)).calibrate(m);
  const Errors e = errors(truth, r);
  report("simulator model", e, r);
  EXPECT_LT(e.hard_iron_uT, 0.5);
  EXPECT_LT(e.soft_iron_rel, 0.01);
  EXPECT_LT(e.heading_rms_deg, 1.0);
}

TEST(MagCalibration, HuberWeightsMarkTheOutliers) {
  const Magnetometer mag;
  const auto m = level_turn(mag, {.outlier_fraction = 0.1, .seed = 3});
  const CalibrationResult r = MagnetometerCalibrator(options(mag)).calibrate(m);
  ASSERT_EQ(r.ellipse.weights.size(), m.size());
  ASSERT_EQ(r.plane.weights.size(), m.size());
  for (double w : r.ellipse.weights) {
    EXPECT_GT(w, 0.0);
    EXPECT_LE(w, 1.0);
  }
}

TEST(MagCalibration, FittersRefuseTooFewPoints) {
  const std::vector<Eigen::Vector3d> three(2, Eigen::Vector3d::Ones());
  EXPECT_THROW(PlaneFitter().fit(three), std::invalid_argument);
  const std::vector<Eigen::Vector2d> four(4, Eigen::Vector2d::Ones());
  EXPECT_THROW(EllipseFitter().fit(four), std::invalid_argument);
}

// Each gate rejects a crafted bad input and says why.
namespace {

GateVerdict verdict(const Magnetometer& mag, const TurnOptions& t, const CalibrationGateParameters& g = {}) {
  const GateVerdict v = check_calibration(MagnetometerCalibrator(options(mag)).calibrate(level_turn(mag, t)).calibration, g);
  std::printf("  gate verdict: %s\n", v.summary().c_str());
  return v;
}

}  // namespace

TEST(MagCalibrationGates, PartialTurnFailsCoverage) {
  const GateVerdict v = verdict(Magnetometer{}, {.turn_deg = 270.0});
  EXPECT_TRUE(v.failed(Gate::kCoverage));
  EXPECT_NE(v.summary().find("360"), std::string::npos);
}

TEST(MagCalibrationGates, NoisyDataFailsResidual) {
  Magnetometer mag;
  mag.noise_uT = 2.0;
  CalibratorOptions o = options(mag);
  o.plane.noise_uT = o.ellipse.noise_uT = 0.3;  // the configured noise is the sensor's usual
  const GateVerdict v = check_calibration(MagnetometerCalibrator(o).calibrate(level_turn(mag, {})).calibration);
  std::printf("  gate verdict: %s\n", v.summary().c_str());
  EXPECT_TRUE(v.failed(Gate::kResidual));
}

TEST(MagCalibrationGates, DisturbedSiteFailsOutliers) {
  EXPECT_TRUE(verdict(Magnetometer{}, {.outlier_fraction = 0.5}).failed(Gate::kOutliers));
}

TEST(MagCalibrationGates, FieldRadiusAgainstReferenceAndEarthRange) {
  EXPECT_TRUE(verdict(Magnetometer{}, {}, {.reference_horizontal_uT = 30.0}).failed(Gate::kFieldRadius));
  Magnetometer strong;
  strong.field_enu = {0.0, 60.0, -20.0};
  EXPECT_TRUE(verdict(strong, {}).failed(Gate::kFieldRadius));
}

TEST(MagCalibrationGates, StrongSoftIronFailsAxisRatio) {
  Magnetometer mag;
  mag.S = Eigen::Vector3d(1.5, 0.8, 1.0).asDiagonal();
  EXPECT_TRUE(verdict(mag, {}).failed(Gate::kAxisRatio));
}

TEST(MagCalibrationGates, TiltedTurnFailsMisalignment) {
  Magnetometer mag;
  mag.A = rot_zyx(0.0, 0.0, 20.0 * kDeg);
  EXPECT_TRUE(verdict(mag, {}).failed(Gate::kMisalignment));
}

TEST(MagCalibrationGates, LargeOffsetFailsHardIron) {
  Magnetometer mag;
  mag.h = {180.0, 0.0, 0.0};
  EXPECT_TRUE(verdict(mag, {}).failed(Gate::kHardIron));
}

TEST(MagCalibrationGates, TooFewPointsFailsPointCount) {
  EXPECT_TRUE(verdict(Magnetometer{}, {.points = 30}).failed(Gate::kPointCount));
}

TEST(MagCalibrationGates, CraftedStatisticsFailConvergenceAndPlaneSpan) {
  MagnetometerCalibration c;
  c.field_radius_uT = 20.0;
  c.stats.points = 500;
  c.stats.converged = false;
  c.stats.in_plane_ratio = 0.1;  // points along a line: the plane's in-plane axes are unknown
  const GateVerdict v = check_calibration(c);
  EXPECT_TRUE(v.failed(Gate::kConvergence));
  EXPECT_TRUE(v.failed(Gate::kPlaneSpan));
  EXPECT_FALSE(v.failed(Gate::kCoverage));
  std::printf("  gate verdict: %s\n", v.summary().c_str());
}
