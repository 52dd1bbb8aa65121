#pragma once
// Angle wrapping for pdrnav's heading conventions (plugin_abi.h, docs/conventions.md):
// compass headings live in [0, 2pi), differences and corrections in [-pi, pi]. Header-only and
// dependency-free, so the host, the built-in plugins and third-party plugins wrap alike.
#include <cmath>
#include <numbers>

namespace pdrnav::angles {

inline constexpr double kTwoPi = 2.0 * std::numbers::pi;
inline constexpr double kDegToRad = std::numbers::pi / 180.0;

// The nearest equivalent angle to 0: [-pi, pi] (IEEE remainder; +-pi both possible).
inline double wrap_pi(double a) { return std::remainder(a, kTwoPi); }

// A compass heading in [0, 2pi). -1e-17 + 2pi rounds to 2pi in doubles: that is 0.
inline double wrap_two_pi(double a) {
  a = std::fmod(a, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  return a >= kTwoPi ? 0.0 : a;
}

}  // namespace pdrnav::angles
