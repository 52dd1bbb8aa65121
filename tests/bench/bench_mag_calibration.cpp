// The two-step magnetometer calibration (plane fit + robust Ceres ellipse fit, paper
// section 3) on a 2,000-point level turn with one-sided outliers. Target: <= 20 ms (Release).
#include <benchmark/benchmark.h>

#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "pdrnav/magnetometer/magnetometer_calibration.hpp"

namespace {

using namespace pdrnav::magnetometer;

std::vector<Eigen::Vector3d> turn(std::size_t n, double outlier_fraction) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  const Eigen::Matrix3d a = (Eigen::AngleAxisd(0.3 * kDeg, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-1.5 * kDeg, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(2.0 * kDeg, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  Eigen::Matrix3d s;
  s << 1.04, 0.02, 0.01, 0.02, 0.97, 0.015, 0.01, 0.015, 1.02;
  const Eigen::Vector3d h(12.0, -7.0, 5.0), b(0.0, 20.0, -45.0);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 0.3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> m;
  for (std::size_t i = 0; i < n; ++i) {
    const double yaw = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    Eigen::Vector3d v = a * s * (Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()) * b) + h;
    v += Eigen::Vector3d(g(rng), g(rng), g(rng));
    if (u(rng) < outlier_fraction) v += (3.0 + 17.0 * u(rng)) * Eigen::Vector3d(1.0, 0.5, 0.2).normalized();
    m.push_back(v);
  }
  return m;
}

void BM_MagCalibration2000(benchmark::State& state) {
  const auto m = turn(2000, static_cast<double>(state.range(0)) / 100.0);
  const MagnetometerCalibrator calibrator;
  int iterations = 0;
  for (auto _ : state) {
    const CalibrationResult r = calibrator.calibrate(m);
    iterations = r.ellipse.solver_iterations;
    benchmark::DoNotOptimize(r.calibration.hard_iron_uT);
  }
  state.counters["solver_iterations"] = iterations;
}
BENCHMARK(BM_MagCalibration2000)->Arg(0)->Arg(10)->Arg(20)->ArgName("outlier_pct")->Unit(benchmark::kMillisecond);

}  // namespace
