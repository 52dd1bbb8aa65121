// Strapdown mechanization against closed-form motion.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "pdrnav/core/initial_alignment.hpp"
#include "pdrnav/core/strapdown.hpp"

namespace pdrnav {
namespace {

constexpr double kG = 9.80665;
const double kPi = std::numbers::pi;

TEST(Strapdown, StaticTiltedBodyStaysPut) {
  const Eigen::Quaterniond q = quaternion_from_euler(0.3, -0.6, 1.1);
  const Eigen::Vector3d f = q.conjugate() * Eigen::Vector3d(0, 0, kG);
  Strapdown ins(kG);
  NavState s;
  s.q_nb = q;
  ins.reset(s);
  for (int k = 0; k < 2000; ++k) ins.integrate(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), f, f, 0.005);
  EXPECT_LT(ins.state().p.norm(), 1e-9);
  EXPECT_LT(ins.state().v.norm(), 1e-10);
  EXPECT_LT(ins.state().q_nb.angularDistance(q), 1e-12);
}

TEST(Strapdown, ConstantRotationAt600DegPerSecondIsExactAt60Hz) {
  // 600 deg/s about a skew axis at 60 Hz is 10 deg per sample: the exponential map is exact.
  const Eigen::Vector3d w = Eigen::Vector3d(0.2, -0.4, 1.0).normalized() * (600.0 * kPi / 180.0);
  Strapdown ins(kG);
  ins.reset(NavState{});
  const double dt = 1.0 / 60.0;
  for (int k = 0; k < 60; ++k) ins.integrate(w, w, Eigen::Vector3d(0, 0, kG), Eigen::Vector3d(0, 0, kG), dt);
  const Eigen::Quaterniond expected(Eigen::AngleAxisd(w.norm() * 1.0, w.normalized()));
  EXPECT_LT(ins.state().q_nb.angularDistance(expected), 1e-9);
}

TEST(Strapdown, RotationVectorExponentialHandlesSmallAndLargeAngles) {
  for (double a : {0.0, 1e-9, 1e-4, 0.5, 3.0, 6.0}) {
    const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, -2).normalized();
    const Eigen::Quaterniond q = quaternion_from_rotation_vector(axis * a);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_LT(q.angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(a, axis))), 1e-12) << a;
  }
}

// A foot-like analytic trajectory: a 10 m circle walked at 1.2 m/s while the body pitches
// +-40 deg at 1 Hz and bobs vertically; body x along the path.
struct AnalyticWalk {
  double r = 10.0, speed = 1.2, pitch_amp = 40.0 * kPi / 180.0, pitch_hz = 1.0, bob = 0.1;
  double omega() const { return speed / r; }
  Eigen::Vector3d position(double t) const {
    const double a = omega() * t;
    return {r * std::cos(a), r * std::sin(a), bob * std::sin(2 * kPi * pitch_hz * t)};
  }
  Eigen::Vector3d acceleration(double t) const {
    const double a = omega() * t, w2 = omega() * omega(), b = 2 * kPi * pitch_hz;
    return {-r * w2 * std::cos(a), -r * w2 * std::sin(a), -bob * b * b * std::sin(b * t)};
  }
  double yaw(double t) const { return omega() * t + kPi / 2; }
  double pitch(double t) const { return pitch_amp * std::sin(2 * kPi * pitch_hz * t); }
  Eigen::Quaterniond attitude(double t) const { return quaternion_from_euler(0.0, pitch(t), yaw(t)); }
  Eigen::Vector3d gyro(double t) const {
    // ZYX Euler rates -> body rates with roll = 0.
    const double dpsi = omega(), th = pitch(t);
    const double dth = pitch_amp * 2 * kPi * pitch_hz * std::cos(2 * kPi * pitch_hz * t);
    return {-dpsi * std::sin(th), dth, dpsi * std::cos(th)};
  }
  Eigen::Vector3d accel(double t) const {
    return attitude(t).conjugate() * (acceleration(t) + Eigen::Vector3d(0, 0, kG));
  }
  Eigen::Vector3d velocity(double t) const {
    const double a = omega() * t, b = 2 * kPi * pitch_hz;
    return {-r * omega() * std::sin(a), r * omega() * std::cos(a), bob * b * std::cos(b * t)};
  }
};

double end_position_error(double rate_hz, double duration_s) {
  const AnalyticWalk walk;
  Strapdown ins(kG);
  NavState s0;
  s0.q_nb = walk.attitude(0);
  s0.p = walk.position(0);
  s0.v = walk.velocity(0);
  ins.reset(s0);
  const double dt = 1.0 / rate_hz;
  const int n = static_cast<int>(std::lround(duration_s * rate_hz));
  for (int k = 1; k <= n; ++k) {
    const double t0 = (k - 1) * dt, t1 = k * dt;
    ins.integrate(walk.gyro(t0), walk.gyro(t1), walk.accel(t0), walk.accel(t1), dt);
  }
  return (ins.state().p - walk.position(n * dt)).norm();
}

TEST(Strapdown, AnalyticTrajectoryConvergesAtSecondOrder) {
  const double e100 = end_position_error(100, 10);
  const double e200 = end_position_error(200, 10);
  const double e820 = end_position_error(820, 10);
  // Without any aiding, 10 s of free inertial navigation on exact samples.
  EXPECT_LT(e820, 0.005);
  EXPECT_LT(e200, 0.05);
  // Halving dt cuts the error about fourfold (second order); allow margin.
  EXPECT_LT(e200, e100 / 3.0);
}

TEST(Strapdown, CorrectionAppliesWorldFrameAttitudeError) {
  Strapdown ins(kG);
  ins.reset(NavState{});
  ins.correct(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0, 0, 0.5));
  EXPECT_EQ(ins.state().p, Eigen::Vector3d(1, 2, 3));
  EXPECT_NEAR(ins.state().v.x(), 0.1, 1e-15);
  EXPECT_NEAR(std::atan2(ins.rotation()(1, 0), ins.rotation()(0, 0)), 0.5, 1e-12);
}

}  // namespace
}  // namespace pdrnav
