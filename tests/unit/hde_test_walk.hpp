#pragma once
// Synthetic walks for the HDE tests (test_hde_*.cpp): a path of true stride directions, the
// PDR's view of it (a heading error that grows with a constant gyro drift, stride noise, a
// mount yaw between the walking direction and body x), and a minimal host that holds the
// correction the way HeadingFusion does (HEADING_CORRECTION: total correction added to the
// PDR heading, held while the aid says nothing).
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "pdrnav/hde/heading_drift_eliminator.hpp"
#include "pdrnav/sdk/angles.hpp"

namespace hde_test {

constexpr double kDeg = std::numbers::pi / 180.0;
using pdrnav::angles::wrap_pi;
using pdrnav::angles::wrap_two_pi;

// True stride directions (compass rad), one per footfall, 1.3 m apart.
class Path {
 public:
  static constexpr double kStride = 1.3;
  Path& straight(double heading_deg, double length_m) {
    const int n = static_cast<int>(std::lround(length_m / kStride));
    for (int i = 0; i < n; ++i) dirs.push_back(heading_deg * kDeg);
    return *this;
  }
  // A corner: one stride halfway round, as a walker cuts it.
  Path& corner(double from_deg, double to_deg) {
    dirs.push_back((from_deg + 0.5 * wrap_pi((to_deg - from_deg) * kDeg) / kDeg) * kDeg);
    return *this;
  }
  // An arc of the given radius (clockwise positive angle).
  Path& arc(double start_deg, double radius_m, double angle_deg) {
    const int n = static_cast<int>(std::lround(std::abs(angle_deg) * kDeg * radius_m / kStride));
    for (int i = 0; i < n; ++i) dirs.push_back((start_deg + angle_deg * (i + 0.5) / n) * kDeg);
    return *this;
  }
  std::vector<double> dirs;
};

struct WalkErrors {
  double drift_deg_h = 0.0;       // the PDR heading gains this (clockwise)
  double stride_noise_deg = 1.0;  // walked-direction noise per stride
  double mount_yaw_deg = 7.0;     // body x vs walking direction
  double heading_walk_deg2_s = 0.01;  // the PDR's heading variance growth
  double stride_interval_s = 1.1;
  double initial_sigma_deg = 0.5;     // the PDR's heading sigma at the start
  unsigned seed = 1;
};

struct FootfallRecord {
  double t = 0.0;
  double true_dir = 0.0;         // true walked direction of this stride
  double fused_walk_dir = 0.0;   // the stride's direction as the host's track has it
  double pdr_walk_dir = 0.0;     // the same without any correction
  double correction = 0.0;       // held after this footfall
  double pdr_heading = 0.0;
  pdrnav::hde::HdeOutput out;
};

// A host like HeadingFusion with one aid: the fused heading before each footfall is the PDR
// heading plus the held correction; a HEADING_CORRECTION output replaces the held one.
class Host {
 public:
  explicit Host(pdrnav::hde::HeadingDriftEliminator& aid) : aid_(aid) {}

  // One footfall: fills the host fields of in, runs the aid, applies its output.
  FootfallRecord step(pdrnav::hde::FootfallInput in, double true_dir) {
    if (in.fused_absolute) correction_ = wrap_pi(correction_ - in.rest_heading_correction_rad);
    in.fused_heading_rad = wrap_two_pi(in.pdr_heading_rad + correction_);
    in.fused_heading_variance_rad2 = variance_ + std::max(0.0, in.pdr_heading_variance_rad2 - pdr_variance_at_);
    in.fused_absolute = absolute_;
    FootfallRecord r;
    r.t = in.t_s;
    r.true_dir = true_dir;
    r.out = aid_.on_footfall(in);
    if (r.out.has_correction) {
      correction_ = wrap_pi(r.out.correction_rad);
      variance_ = r.out.variance_rad2;
      pdr_variance_at_ = in.pdr_heading_variance_rad2;
    }
    r.correction = correction_;
    r.pdr_heading = in.pdr_heading_rad;
    r.pdr_walk_dir = std::atan2(in.step_east_m, in.step_north_m);
    r.fused_walk_dir = r.pdr_walk_dir + correction_;
    return r;
  }
  double correction() const { return correction_; }
  void set_absolute(bool a) { absolute_ = a; }
  void set_correction(double c) { correction_ = c; }

 private:
  pdrnav::hde::HeadingDriftEliminator& aid_;
  double correction_ = 0.0;
  double variance_ = 0.0;
  double pdr_variance_at_ = 0.0;
  bool absolute_ = false;
};

// The PDR's footfalls along a path, one per stride, from t0.
class Pdr {
 public:
  explicit Pdr(const WalkErrors& e)
      : e_(e), rng_(e.seed), noise_(0.0, 1.0), variance_(std::pow(e.initial_sigma_deg * kDeg, 2)) {}

  // The PDR's footfall for a stride of true direction dir (and a time step of dt, or the
  // default stride interval).
  pdrnav::hde::FootfallInput footfall(double dir, double length = Path::kStride, double dt = -1.0) {
    if (dt < 0) dt = e_.stride_interval_s;
    t_ += dt;
    const double err = e_.drift_deg_h * kDeg / 3600.0 * t_ + offset_;
    const double walk = dir + err + e_.stride_noise_deg * kDeg * noise_(rng_);
    pdrnav::hde::FootfallInput in;
    in.t_s = t_;
    in.dt_s = dt;
    in.step_east_m = length * std::sin(walk);
    in.step_north_m = length * std::cos(walk);
    const double heading = wrap_two_pi(dir + err + e_.mount_yaw_deg * kDeg);
    in.pdr_heading_rad = heading;
    in.motion_heading_increment_rad = started_ ? wrap_pi(heading - last_heading_) : 0.0;
    last_heading_ = heading;
    started_ = true;
    variance_ += e_.heading_walk_deg2_s * kDeg * kDeg * dt;
    in.pdr_heading_variance_rad2 = variance_;
    in.pdr_vertical_gyro_bias_rad_s = vertical_bias_;
    in.pdr_vertical_gyro_bias_variance = vertical_bias_variance_;
    return in;
  }
  // The gyro bias wanders: from now on the PDR drifts at drift_deg_h (continuously: the
  // error gathered so far stays), and its bias estimate does not know.
  void wander(double drift_deg_h) {
    offset_ += (e_.drift_deg_h - drift_deg_h) * kDeg / 3600.0 * t_;
    e_.drift_deg_h = drift_deg_h;
  }
  // A rest: the PDR's zero angular rate update re-estimates its bias, so that from now on it
  // drifts at drift_deg_h, and reports the estimate's change (a drift that falls by D is an
  // estimate that fell by D) and its variance.
  void rest_rebias(double drift_deg_h, double bias_sigma_deg_h) {
    vertical_bias_ -= (e_.drift_deg_h - drift_deg_h) * kDeg / 3600.0;
    wander(drift_deg_h);
    vertical_bias_variance_ = std::pow(bias_sigma_deg_h * kDeg / 3600.0, 2);
  }
  // The PDR corrects its own heading error by r (a rest): its heading jumps by r from now on.
  void rest_correction(double r) { offset_ += r; }
  double heading_error(double t) const { return e_.drift_deg_h * kDeg / 3600.0 * t + offset_; }
  double t() const { return t_; }

 private:
  WalkErrors e_;
  std::mt19937 rng_;
  std::normal_distribution<double> noise_;
  double t_ = 0.0;
  double offset_ = 0.0;
  double vertical_bias_ = 0.0;
  double vertical_bias_variance_ = std::numeric_limits<double>::quiet_NaN();
  double last_heading_ = 0.0;
  bool started_ = false;
  double variance_;
};

// Default parameters as the plugin reads them (hde_plugin.cpp), grid or straight-path mode.
inline pdrnav::hde::HdeParams default_params(pdrnav::hde::Mode mode = pdrnav::hde::Mode::grid) {
  pdrnav::hde::HdeParams p;
  p.mode = mode;
  p.grid_rad = 90.0 * kDeg;
  p.max_leg_error_rad = 5.0 * kDeg;
  p.path_sigma_rad = 1.5 * kDeg;
  p.gate_sigmas = 3.0;
  p.max_refusals = 3;
  p.resume_legs = 3;
  p.learn_legs = 2;
  p.turn_noise_fraction = 0.01;
  p.heading_noise_rad2_s = 4.9e-3 * kDeg * kDeg;
  p.leg.window_strides = 4;
  p.leg.spread_rad = 6.0 * kDeg;
  p.leg.min_stride_m = 0.5;
  p.leg.max_stride_interval_s = 3.0;
  p.leg.stride_sigma_rad = 2.0 * kDeg;
  p.leg.curvature_sigmas = 3.0;
  p.leg.curvature_window_m = mode == pdrnav::hde::Mode::straight_path ? 90.0 : 60.0;  // as the plugin
  p.filter.drift_prior_sigma_rad_s = 80.0 * kDeg / 3600.0;
  p.filter.drift_walk_rad_s_sqrt_s = 4.6 * kDeg / 3600.0;
  p.leg.drift_walk_rad_s_sqrt_s = p.filter.drift_walk_rad_s_sqrt_s;
  return p;
}

// Walks a whole path through the aid and the host; records every footfall.
inline std::vector<FootfallRecord> walk(const Path& path, Pdr& pdr, Host& host) {
  std::vector<FootfallRecord> r;
  for (double d : path.dirs) r.push_back(host.step(pdr.footfall(d), d));
  return r;
}

// Error of the host's walked direction against the truth (rad), averaged over records
// [from, to) whose true direction equals that of record `from` (a straight leg).
inline double leg_error(const std::vector<FootfallRecord>& r, std::size_t from, std::size_t to) {
  double s = 0.0;
  for (std::size_t i = from; i < to; ++i) s += wrap_pi(r[i].fused_walk_dir - r[i].true_dir);
  return s / static_cast<double>(to - from);
}

}  // namespace hde_test
