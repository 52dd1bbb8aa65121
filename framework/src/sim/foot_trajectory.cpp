#include "pdrnav/sim/foot_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pdrnav::sim {

namespace {

constexpr double kG = 9.80665;
constexpr double kPivotS = 0.4;  // longest pivot in a stance, s

// A profile value and its first two derivatives with respect to its argument.
struct D2 {
  double f = 0, d = 0, dd = 0;
};

// Septic smoothstep 0 -> 1 on [0, 1]: first three derivatives vanish at both ends.
D2 smoothstep(double x) {
  if (x <= 0.0) return {0, 0, 0};
  if (x >= 1.0) return {1, 0, 0};
  const double y = 1.0 - x;
  return {x * x * x * x * (35.0 - 84.0 * x + 70.0 * x * x - 20.0 * x * x * x), 140.0 * x * x * x * y * y * y,
          420.0 * x * x * y * y * (1.0 - 2.0 * x)};
}

// Bump 64 x^3 (1-x)^3 on [0, 1] (peak 1 at 0.5), C2 at its ends.
D2 bump(double x) {
  if (x <= 0.0 || x >= 1.0) return {0, 0, 0};
  const double y = 1.0 - x;
  const double z = 1.0 - 2.0 * x;
  return {64.0 * x * x * x * y * y * y, 192.0 * x * x * y * y * z, 384.0 * x * y * (z * z - x * y)};
}

// profile(u) stretched onto the window [a, b] of u, derivatives with respect to u.
template <typename F>
D2 windowed(F profile, double u, double a, double b) {
  const double w = b - a;
  const D2 r = profile((u - a) / w);
  return {r.f, r.d / w, r.dd / (w * w)};
}

D2 lerp(double a, double b, const D2& s) { return {a + (b - a) * s.f, (b - a) * s.d, (b - a) * s.dd}; }

void add(D2& acc, const D2& x, double scale = 1.0) {
  acc.f += scale * x.f;
  acc.d += scale * x.d;
  acc.dd += scale * x.dd;
}

Eigen::Matrix3d rot_x(double a) {
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return r;
}
Eigen::Matrix3d rot_y(double a) {
  Eigen::Matrix3d r;
  r << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return r;
}
Eigen::Matrix3d rot_z(double a) {
  Eigen::Matrix3d r;
  r << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return r;
}

// Attitude and body rate from ZYX Euler angles and their time derivatives:
// w_b = Rx^T Ry^T (0, 0, yaw') + Rx^T (0, pitch', 0) + (roll', 0, 0).
void attitude(FootState& s, double yaw, double dyaw, double pitch, double dpitch, double roll, double droll) {
  const Eigen::Matrix3d rx = rot_x(roll), ry = rot_y(pitch);
  s.r_nb = rot_z(yaw) * ry * rx;
  s.omega_b = rx.transpose() * (ry.transpose() * Eigen::Vector3d(0, 0, dyaw) + Eigen::Vector3d(0, dpitch, 0)) +
              Eigen::Vector3d(droll, 0, 0);
  s.yaw = yaw;
}

}  // namespace

FootTrajectory::FootTrajectory(std::vector<Footstep> steps, const GaitParameters& gait)
    : steps_(std::move(steps)), gait_(gait) {}

FootState FootTrajectory::evaluate(double t) {
  if (t < steps_[k_].t_land) k_ = 0;  // moved backwards: restart the cursor
  while (k_ + 1 < steps_.size() && t >= steps_[k_ + 1].t_land) ++k_;
  const Footstep& A = steps_[k_];
  FootState s;
  s.footstep = k_;
  s.context = A.context;
  if (t <= A.t_lift || k_ + 1 == steps_.size()) {
    s.stance = true;
    s.p = A.p;
    // A pivot happens just before push-off, not spread over a long rest (which a ZARU would
    // rightly take for a still foot).
    const double len = std::min(A.t_lift - A.t_land, kPivotS);
    const double t0 = A.t_lift - len;
    const D2 y = lerp(A.yaw_land, A.yaw_lift, smoothstep(len > 0 ? (t - t0) / len : 1.0));
    attitude(s, y.f, len > 0 ? y.d / len : 0.0, A.pitch, 0.0, 0.0, 0.0);
    return s;
  }
  const Footstep& B = steps_[k_ + 1];
  s.stance = false;
  s.context = B.context;
  const double T = B.t_land - A.t_lift;
  const double u = (t - A.t_lift) / T;
  const double it = 1.0 / T, it2 = it * it;

  // Position: chord progress, height profile and clearance, all in u.
  const D2 prog = smoothstep(u);
  const D2 rise = A.vertical > 0   ? windowed(smoothstep, u, 0.0, 0.7)
                  : A.vertical < 0 ? windowed(smoothstep, u, 0.3, 1.0)
                                   : prog;
  const D2 lift = bump(u);
  const Eigen::Vector3d d = B.p - A.p;
  for (int i = 0; i < 2; ++i) {
    s.p[i] = A.p[i] + d[i] * prog.f;
    s.v[i] = d[i] * prog.d * it;
    s.a[i] = d[i] * prog.dd * it2;
  }
  s.p.z() = A.p.z() + d.z() * rise.f + A.clearance_m * lift.f;
  s.v.z() = (d.z() * rise.d + A.clearance_m * lift.d) * it;
  s.a.z() = (d.z() * rise.dd + A.clearance_m * lift.dd) * it2;

  // Heel-strike burst: a windowed sinusoid in time (mostly vertical, some along the walk),
  // ending foot_flat_s before the stance. Displacement amplitude a / (2 pi f)^2: < 1 mm.
  const double dur = std::min(gait_.heel_strike_s, 0.3 * T);
  const double t0 = T - std::min(gait_.foot_flat_s, 0.2 * T) - dur;
  const double tb = (t - A.t_lift) - t0;
  if (gait_.heel_strike_g > 0.0 && tb > 0.0 && tb < dur) {
    const double w = 2.0 * std::numbers::pi * gait_.heel_strike_hz;
    const double amp = gait_.heel_strike_g * kG / (w * w);
    const D2 win = windowed(bump, tb, 0.0, dur);
    const double sn = std::sin(w * tb), cs = std::cos(w * tb);
    const double f = win.f * sn, df = win.d * sn + win.f * w * cs,
                 ddf = win.dd * sn + 2.0 * win.d * w * cs - win.f * w * w * sn;
    const double horiz = d.head<2>().norm();
    Eigen::Vector3d e(0.0, 0.0, 1.0);
    if (horiz > 1e-6) e.head<2>() = 0.4 * d.head<2>() / horiz;
    e.normalize();
    s.p += amp * f * e;
    s.v += amp * df * e;
    s.a += amp * ddf * e;
  }

  // Attitude.
  const D2 yaw = lerp(A.yaw_lift, B.yaw_land, prog);
  D2 pitch = lerp(A.pitch, B.pitch, prog);
  add(pitch, windowed(bump, u, 0.0, 0.55), A.toe_off_rad);
  add(pitch, windowed(bump, u, 0.45, 1.0), -A.heel_strike_rad);
  const D2 roll = {A.roll_rad * lift.f, A.roll_rad * lift.d, 0.0};
  attitude(s, yaw.f, yaw.d * it, pitch.f, pitch.d * it, roll.f, roll.d * it);
  return s;
}

}  // namespace pdrnav::sim
