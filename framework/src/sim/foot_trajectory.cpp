#include "pdrnav/sim/foot_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pdrnav::sim {

namespace {

constexpr double kG = 9.80665;
// Rocker end rates, as multiples of the rocker's mean rate: the foot leaves the ground with its
// heel still rising, and lands already rolling down (the foot slap), so neither end of a
// stance is at rest.
constexpr double kToeOffRateGain = 1.0;
constexpr double kHeelStrikeRateGain = 1.0;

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
// Quintic Hermite on [0, T]: takes (f0, d0, dd0) at 0 to (f1, d1, dd1) at T; C2 wherever
// two pieces share their end values. Evaluated at s in [0, T], derivatives in s.
template <typename V>
struct Quintic {
  V c0, c1, c2, c3, c4, c5;
  Quintic(const V& f0, const V& d0, const V& dd0, const V& f1, const V& d1, const V& dd1, double T) {
    const V e = f1 - f0 - d0 * T - dd0 * (0.5 * T * T);
    const V ed = d1 - d0 - dd0 * T;
    const V edd = dd1 - dd0;
    const double T2 = T * T, T3 = T2 * T;
    c0 = f0;
    c1 = d0;
    c2 = dd0 * 0.5;
    c3 = (e * 10.0 - ed * (4.0 * T) + edd * (0.5 * T2)) / T3;
    c4 = (e * -15.0 + ed * (7.0 * T) - edd * T2) / (T3 * T);
    c5 = (e * 6.0 - ed * (3.0 * T) + edd * (0.5 * T2)) / (T3 * T2);
  }
  V f(double s) const { return c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5)))); }
  V d(double s) const { return c1 + s * (c2 * 2.0 + s * (c3 * 3.0 + s * (c4 * 4.0 + s * c5 * 5.0))); }
  V dd(double s) const { return c2 * 2.0 + s * (c3 * 6.0 + s * (c4 * 12.0 + s * c5 * 20.0)); }
};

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

// Its time derivative, for ZYX Euler angles (value, rate, acceleration each).
Eigen::Vector3d body_rate_derivative(const D2& yaw, const D2& pitch, const D2& roll) {
  const double sp = std::sin(pitch.f), cp = std::cos(pitch.f), sr = std::sin(roll.f), cr = std::cos(roll.f);
  const double dy = yaw.d, dp = pitch.d, dr = roll.d;
  return {roll.dd - cp * dp * dy - sp * yaw.dd,
          -sr * dr * dp + cr * pitch.dd + cr * dr * cp * dy - sr * sp * dp * dy + sr * cp * yaw.dd,
          -cr * dr * dp - sr * pitch.dd - sr * dr * cp * dy - cr * sp * dp * dy + cr * cp * yaw.dd};
}

D2 operator+(const D2& a, const D2& b) { return {a.f + b.f, a.d + b.d, a.dd + b.dd}; }
D2 product(const D2& a, const D2& b) { return {a.f * b.f, a.d * b.f + a.f * b.d, a.dd * b.f + 2.0 * a.d * b.d + a.f * b.dd}; }

}  // namespace

FootTrajectory::FootTrajectory(std::vector<Footstep> steps, const GaitParameters& gait)
    : steps_(std::move(steps)), gait_(gait) {}

namespace {

// Pitch of a rocker, u seconds into it. Each rocker has a fast part (the slap after heel
// strike, the push before toe-off) and a slow part next to foot-flat, where the foot still
// rolls at up to midstance_roll_rad_s (a real foot is never still for long in a stride):
//   heel rocker:     landing pitch (already rolling down) -fast-> slow roll -slow-> flat, at rest;
//   forefoot rocker: flat, at rest -slow-> slow roll -fast-> lift-off pitch and rate.
D2 rocker_pitch(const Footstep& f, const GaitParameters& g, double u, bool heel) {
  const double T = heel ? f.heel_rocker_s : f.forefoot_rocker_s;
  const double ts = g.midstance_roll_fraction * T, tf = T - ts;  // slow and fast parts
  const double wm = g.midstance_roll_rad_s;
  const double end = heel ? f.land_pitch : f.lift_pitch;
  const double slow = std::copysign(std::min(0.5 * wm * ts, 0.5 * std::abs(end - f.pitch)), end - f.pitch);
  const double mid = f.pitch + slow;  // pitch where the slow part meets the fast part
  const double rate = ts > 0.0 ? 2.0 * std::abs(slow) / ts * (heel ? -1.0 : 1.0) * (end < f.pitch ? -1.0 : 1.0) : 0.0;
  auto eval = [](const Quintic<double>& q, double x) { return D2{q.f(x), q.d(x), q.dd(x)}; };
  if (heel) {
    const double w0 = kHeelStrikeRateGain * (f.pitch - f.land_pitch) / T;
    if (u < tf) return eval(Quintic<double>(f.land_pitch, w0, 0.0, mid, rate, 0.0, tf), u);
    return eval(Quintic<double>(mid, rate, 0.0, f.pitch, 0.0, 0.0, ts), u - tf);
  }
  if (u < ts) return eval(Quintic<double>(f.pitch, 0.0, 0.0, mid, rate, 0.0, ts), u);
  const double w1 = kToeOffRateGain * (f.lift_pitch - f.pitch) / T;
  return eval(Quintic<double>(mid, rate, 0.0, f.lift_pitch, w1, 0.0, tf), u - ts);
}

}  // namespace

FootState FootTrajectory::rocker(const Footstep& f, double t, bool heel) const {
  // The foot rolls without slipping over its roll-over arc (radius rho, centre C fixed in the
  // foot): C moves parallel to the floor by rho times the pitch change, and the sensor sits at
  // r from C (body), so p = C + R r, v = C' + R (w x r), a = C'' + R (w' x r + w x (w x r)).
  // The forefoot rocker also carries the stance's share of a corner, turned on the ball of
  // the foot (yaw about the vertical through C).
  FootState s;
  const double rho = gait_.rollover_radius_m;
  const Eigen::Vector3d r(gait_.sensor_ahead_m, 0.0, gait_.sensor_height_m - rho);
  const double u = heel ? t - f.t_land : t - f.t_heel_off();
  const D2 q = rocker_pitch(f, gait_, u, heel);
  const double th = q.f, dth = q.d, ddth = q.dd;
  const D2 y = heel ? D2{f.yaw_land, 0.0, 0.0}
                    : lerp(f.yaw_land, f.yaw_lift, windowed(smoothstep, u, 0.0, f.forefoot_rocker_s));
  attitude(s, y.f, y.d, th, dth, 0.0, 0.0);
  const double st = std::sin(th), ct = std::cos(th);
  const Eigen::Vector3d w(-st * y.d, dth, ct * y.d);
  const Eigen::Vector3d dw(-ct * dth * y.d - st * y.dd, ddth, -st * dth * y.d + ct * y.dd);
  // Arc centre: where it is at foot-flat (yaw_land, flat pitch), plus the roll along the floor.
  const Eigen::Vector3d c_flat = f.p - rot_z(f.yaw_land) * rot_y(f.pitch) * r;
  const double cs = std::cos(f.pitch), ss = std::sin(f.pitch);
  const double cy = std::cos(y.f), sy = std::sin(y.f);
  const Eigen::Vector3d e(cs * cy, cs * sy, -ss), e1(-cs * sy, cs * cy, 0.0), e2(-cs * cy, -cs * sy, 0.0);
  const double g = th - f.pitch;
  const Eigen::Vector3d c = c_flat + rho * g * e;
  const Eigen::Vector3d dc = rho * (dth * e + g * y.d * e1);
  const Eigen::Vector3d ddc = rho * (ddth * e + (2.0 * dth * y.d + g * y.dd) * e1 + g * y.d * y.d * e2);
  s.p = c + s.r_nb * r;
  s.v = dc + s.r_nb * w.cross(r);
  s.a = ddc + s.r_nb * (dw.cross(r) + w.cross(w.cross(r)));
  s.stance = false;
  return s;
}

FootState FootTrajectory::flat(std::size_t k, double t) const {
  // Foot flat. Two small motions of the foot on the floor, both rotations about the sole's
  // contact below the sensor, so the sensor moves a little as a rolling foot does:
  // - the wobble, a rocking (pitch, and half as much roll) at stance_wobble_hz;
  // - over a rest, the creep of weight shifting: a slow wander about all three axes, each
  //   sin(2 pi t / rest_creep_period_s + phase) x rest_creep_tilt_rad (rest_creep_turn_rad
  //   about the vertical), under a window that rises from 0 over an eighth of the period
  //   after foot-flat and falls back to 0 before heel-off (a standing start has no rise: it
  //   begins displaced). A walking stance's foot-flat is too short for the window to open.
  //   The phases are fixed per footstep (the golden-ratio sequence): the path is the
  //   scenario's, the seed only draws the sensor errors.
  // Without either it is exactly still.
  const Footstep& A = steps_[k];
  FootState s;
  s.stance = true;
  s.p = A.p;
  const double t_flat = A.t_flat(), t_off = A.t_heel_off();
  D2 yaw{A.yaw_land, 0, 0}, pitch{A.pitch, 0, 0}, roll{0, 0, 0};
  bool moves = false;
  if (gait_.stance_wobble_rad_s > 0.0 && t_off > t_flat) {
    const double w = 2.0 * std::numbers::pi * gait_.stance_wobble_hz, amp = gait_.stance_wobble_rad_s / w;
    const D2 win = windowed(bump, t, t_flat, t_off);
    const double tt = t - t_flat, sn = std::sin(w * tt), cs = std::cos(w * tt);
    const D2 th = {amp * win.f * sn, amp * (win.d * sn + win.f * w * cs),
                   amp * (win.dd * sn + 2.0 * win.d * w * cs - win.f * w * w * sn)};
    pitch = pitch + th;
    roll = roll + D2{0.5 * th.f, 0.5 * th.d, 0.5 * th.dd};
    moves = true;
  }
  if ((gait_.rest_creep_tilt_rad > 0.0 || gait_.rest_creep_turn_rad > 0.0) && t_off > t_flat) {
    const double tau = gait_.rest_creep_period_s / 8.0;
    const D2 fall = windowed(smoothstep, t_off - t, 0.0, tau);  // derivatives in -t
    D2 win{fall.f, -fall.d, fall.dd};
    if (k > 0) win = product(windowed(smoothstep, t, t_flat, t_flat + tau), win);
    const double w = 2.0 * std::numbers::pi / gait_.rest_creep_period_s, tt = t - t_flat;
    D2* axes[3] = {&yaw, &pitch, &roll};
    const double amp[3] = {gait_.rest_creep_turn_rad, gait_.rest_creep_tilt_rad, gait_.rest_creep_tilt_rad};
    for (int i = 0; i < 3; ++i) {
      double phase = 0.6180339887498949 * static_cast<double>(k + 1) + 0.25 * i;
      phase = 2.0 * std::numbers::pi * (phase - std::floor(phase));
      const double sn = std::sin(w * tt + phase), cs = std::cos(w * tt + phase);
      const D2 wave{amp[i] * sn, amp[i] * w * cs, -amp[i] * w * w * sn};
      *axes[i] = *axes[i] + product(win, wave);
    }
    moves = true;
  }
  attitude(s, yaw.f, yaw.d, pitch.f, pitch.d, roll.f, roll.d);
  if (!moves) return s;
  const Eigen::Vector3d dw = body_rate_derivative(yaw, pitch, roll);
  const Eigen::Vector3d r(gait_.sensor_ahead_m, 0.0, gait_.sensor_height_m);  // from the contact
  const Eigen::Vector3d c = A.p - rot_z(A.yaw_land) * rot_y(A.pitch) * r;
  s.p = c + s.r_nb * r;
  s.v = s.r_nb * s.omega_b.cross(r);
  s.a = s.r_nb * (dw.cross(r) + s.omega_b.cross(s.omega_b.cross(r)));
  return s;
}

FootState FootTrajectory::evaluate(double t) {
  if (t < steps_[k_].t_land) k_ = 0;  // moved backwards: restart the cursor
  while (k_ + 1 < steps_.size() && t >= steps_[k_ + 1].t_land) ++k_;
  const Footstep& A = steps_[k_];
  if (t <= A.t_lift || k_ + 1 == steps_.size()) {
    FootState s;
    if (A.heel_rocker_s > 0.0 && t < A.t_flat()) {
      s = rocker(A, t, true);
    } else if (A.forefoot_rocker_s > 0.0 && t > A.t_heel_off()) {
      s = rocker(A, t, false);
    } else {
      s = flat(k_, t);
    }
    s.footstep = k_;
    s.context = A.context;
    return s;
  }
  const Footstep& B = steps_[k_ + 1];
  FootState s;
  s.footstep = k_;
  s.stance = false;
  s.context = B.context;
  const double T = B.t_land - A.t_lift;
  const double tau = t - A.t_lift;
  const double u = tau / T;
  const double it = 1.0 / T, it2 = it * it;

  // Position: from the toe-off state to the heel-strike state (quintic, so position, velocity
  // and acceleration join the rockers), plus the stairs' early/late rise and the clearance.
  const FootState off = A.forefoot_rocker_s > 0.0 ? rocker(A, A.t_lift, false) : FootState{A.p};
  const FootState on = B.heel_rocker_s > 0.0 ? rocker(B, B.t_land, true) : FootState{B.p};
  const Quintic<Eigen::Vector3d> path(off.p, off.v, off.a, on.p, on.v, on.a, T);
  s.p = path.f(tau);
  s.v = path.d(tau);
  s.a = path.dd(tau);
  const D2 prog = smoothstep(u);
  const D2 rise = A.vertical > 0   ? windowed(smoothstep, u, 0.0, 0.7)
                  : A.vertical < 0 ? windowed(smoothstep, u, 0.3, 1.0)
                                   : prog;
  const D2 lift = bump(u);
  const double dz = on.p.z() - off.p.z();
  s.p.z() += dz * (rise.f - prog.f) + A.clearance_m * lift.f;
  s.v.z() += (dz * (rise.d - prog.d) + A.clearance_m * lift.d) * it;
  s.a.z() += (dz * (rise.dd - prog.dd) + A.clearance_m * lift.dd) * it2;
  const Eigen::Vector3d d = B.p - A.p;

  // Heel-strike burst: a windowed sinusoid in time (mostly vertical, some along the walk),
  // ending foot_flat_s before heel strike. Displacement amplitude a / (2 pi f)^2: < 1 mm.
  const double dur = std::min(gait_.heel_strike_s, 0.3 * T);
  const double t0 = T - std::min(gait_.foot_flat_s, 0.2 * T) - dur;
  const double tb = tau - t0;
  if (gait_.heel_strike_g > 0.0 && !A.lift && tb > 0.0 && tb < dur) {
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

  // Attitude: yaw by the smoothstep, pitch from the toe-off pitch and rate to the heel-strike
  // pitch and rate (quintic, joining the rockers), a small roll bump.
  const D2 yaw = lerp(A.yaw_lift, B.yaw_land, prog);
  const double w_off = A.forefoot_rocker_s > 0.0 ? rocker_pitch(A, gait_, A.forefoot_rocker_s, false).d : 0.0;
  const double w_on = B.heel_rocker_s > 0.0 ? rocker_pitch(B, gait_, 0.0, true).d : 0.0;
  const Quintic<double> pitch(A.lift_pitch, w_off, 0.0, B.land_pitch, w_on, 0.0, T);
  const D2 roll = {A.roll_rad * lift.f, A.roll_rad * lift.d, 0.0};
  attitude(s, yaw.f, yaw.d * it, pitch.f(tau), pitch.d(tau), roll.f, roll.d * it);
  return s;
}

}  // namespace pdrnav::sim
