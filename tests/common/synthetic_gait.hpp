#pragma once
// A synthetic gait whose continuation is known: a stride of period T with a still stance
// (phase 0-0.4: no rotation, gravity only), a swing's pitch-rate burst and a heel strike. Not
// a walk to navigate accurately, a signal to test timing paths on (gaps, jitter, bridges).
#include <cmath>
#include <numbers>

#include "pdrnav/core/imu_sample.hpp"

namespace pdrnav::testing {

inline ImuSample synthetic_gait(double t, double period) {
  const double ph = std::fmod(t, period) / period;  // [0, 1)
  ImuSample s;
  s.t = t;
  const double swing = ph > 0.4 && ph < 0.9 ? std::sin(std::numbers::pi * (ph - 0.4) / 0.5) : 0.0;
  s.gyro = Eigen::Vector3d(0.3 * swing, -6.0 * swing * std::cos(2 * std::numbers::pi * ph), 0.5 * swing * swing);
  s.accel = Eigen::Vector3d(8.0 * swing, 0.5 * swing, 9.8 + 20.0 * std::exp(-std::pow((ph - 0.92) / 0.01, 2)));
  return s;
}

}  // namespace pdrnav::testing
