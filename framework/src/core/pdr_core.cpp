#include "pdrnav/core/pdr_core.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "pdrnav/sdk/angles.hpp"

namespace pdrnav {

namespace {
using angles::wrap_pi;

// The fewest samples a zero yaw-rate block averages, and how many of a rest's blocks set
// the noise level below which none is weighted (see accumulate_rest_rate).
constexpr std::uint32_t kZaruMinBlockSamples = 20;
constexpr std::size_t kZaruVarianceMemory = 256;

double yaw_enu_of(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  return std::atan2(r(1, 0), r(0, 0));
}

// Compass heading (clockwise from north) of an ENU yaw (counter-clockwise from east).
double compass_of(double yaw_enu) {
  return angles::wrap_two_pi(std::numbers::pi / 2 - yaw_enu);
}
}  // namespace

PdrCore::PdrCore(const PdrParameters& params)
    : params_(params),
      clock_(params.timing),
      alignment_(params.alignment, params.detector, params.filter,
                 params.filter.gravity_mps2 > 0 ? params.filter.gravity_mps2 : 9.80665),
      filter_(params.filter) {}

PdrStats PdrCore::stats() const {
  PdrStats s = stats_;
  s.timing = clock_.stats();
  s.alignment_restarts = alignment_.restarts();
  const double var = filter_.covariance()(ErrorStateFilter::kRollingHeight, ErrorStateFilter::kRollingHeight);
  s.rolling_height_m = aligned_ ? rolling_height_ : params_.filter.rolling_height_m;
  s.rolling_height_sigma_m = aligned_ ? std::sqrt(std::max(var, 0.0)) : params_.filter.rolling_height_sigma_m;
  if (aligned_) {
    const auto& p = filter_.covariance();
    const auto sigma = [&p](int i0) {
      return Eigen::Vector3d(p.diagonal().segment<3>(i0).cwiseMax(0.0).cwiseSqrt());
    };
    s.gyro_bias_rad_s = gyro_bias_;
    s.gyro_bias_sigma_rad_s = sigma(ErrorStateFilter::kGyroBias);
    s.accel_bias_mps2 = accel_bias_;
    s.accel_bias_sigma_mps2 = sigma(ErrorStateFilter::kAccelBias);
  } else {
    s.gyro_bias_sigma_rad_s.setConstant(params_.filter.initial_gyro_bias_sigma_rad_s);
    s.accel_bias_sigma_mps2.setConstant(params_.filter.initial_accel_bias_sigma_mps2);
  }
  return s;
}

void PdrCore::start(const AlignmentResult& a) {
  aligned_ = true;
  stats_.aligned_at_t = a.t_end;
  const double g = params_.filter.gravity_mps2 > 0 ? params_.filter.gravity_mps2 : a.gravity_mps2;
  ins_ = Strapdown(g);
  NavState s0;
  s0.q_nb = a.q_nb;
  ins_.reset(s0);
  gyro_bias_.setZero();  // learnt in the rests (initial_alignment.hpp)
  accel_bias_.setZero();
  rolling_height_ = params_.filter.rolling_height_m;
  const auto& f = params_.filter;
  filter_.reset(a.tilt_sigma_rad, f.initial_heading_sigma_rad, f.initial_accel_bias_sigma_mps2,
                f.initial_gyro_bias_sigma_rad_s);
  stats_.aligned_in_motion = a.in_motion;
  clock_.set_nominal_dt(a.nominal_dt_s);
  const double rate = a.nominal_dt_s > 0 ? 1.0 / a.nominal_dt_s : 100.0;
  detector_.emplace(params_.detector, rate, g);
  window_ = detector_->window_samples();
  bridge_.reset(a.nominal_dt_s, params_.timing.max_bridge_s);
  backlog_.clear();
  after_gap_.clear();
  stride_bridged_ = bridge_seam_ = seam_ahead_ = gap_open_ = false;
  motion_ring_.assign(static_cast<std::size_t>(std::max(0.0, std::round(params_.detector.stance_motion_window_s * rate))),
                      MotionStep{});
  motion_filled_ = 0;
  gate_landing_var_ = 0.0;
  gate_yield_pending_ = false;
  ring_.assign(window_, Pending{});
  ring_gyro_.assign(2 * window_, Eigen::Vector3d::Zero());
  ring_accel_.assign(2 * window_, Eigen::Vector3d::Zero());
  pushed_ = 0;
  nav_t_ = a.t_end;
  last_yaw_enu_ = yaw_enu_of(a.q_nb);
  // Integration starts from the last still sample: the foot at rest, level as aligned.
  prev_gyro_.setZero();
  prev_accel_ = a.q_nb.conjugate() * Eigen::Vector3d(0.0, 0.0, a.gravity_mps2);
  prev2_accel_ = prev_accel_;  // at rest before that, too (note_unresolved_motion)
}

bool PdrCore::push(const ImuSample& raw) {
  ++stats_.samples_in;
  ImuSample sample = raw;  // on the navigation clock (timestamp_guard.hpp: clock jumps)
  const double dt = clock_.step(sample);
  if (dt < 0) return false;
  if (aligned_) {
    const bool gap = clock_.last_step_was_gap();
    if (gap_open_) {
      if (!gap) {
        after_gap_.push_back(Pending{sample, dt});
        if (after_gap_.size() < bridge_.samples_to_match()) return false;
        close_gap();
        return drain();
      }
      close_gap();  // another gap: bridge the first with what came; this one is not bridged
    }
    if (gap && backlog_.empty() && params_.timing.max_bridge_s > 0) {
      // Wait for the samples after the gap: the bridge matches its template's phase to them.
      gap_open_ = true;
      after_gap_.assign(1, Pending{sample, dt});
      return false;
    }
    if (backlog_.empty()) {
      bridge_.remember(sample);
      return navigate(sample, dt);
    }
    backlog_.push_back(Pending{sample, dt});
    return drain();
  }
  check_rate();
  if (!alignment_.push(sample, dt)) return false;
  const AlignmentResult& a = alignment_.result();
  start(a);
  bool closed = false;
  for (const auto& p : a.pending) {
    bridge_.remember(p.sample);
    closed |= navigate(p.sample, p.dt);
  }
  return closed;
}

void PdrCore::close_gap() {
  gap_open_ = false;
  after_samples_.clear();
  for (const Pending& p : after_gap_) after_samples_.push_back(p.s);
  filled_.clear();
  if (bridge_.fill(after_samples_, in_stance_, filled_)) {
    double prev = bridge_.last_t();
    const double gap = after_gap_.front().s.t - prev;
    ++stats_.gaps_bridged;
    stats_.bridged_s += gap;
    for (const ImuSample& f : filled_) {
      backlog_.push_back(Pending{f, f.t - prev, true});
      prev = f.t;
    }
    after_gap_.front().dt = after_gap_.front().s.t - prev;
    seam_ahead_ = true;
    inflate_for_bridge(gap);
  }
  for (const Pending& p : after_gap_) backlog_.push_back(p);
  after_gap_.clear();
}

void PdrCore::inflate_for_bridge(double gap_s) {
  // The heading: the walker may have turned otherwise than the repeated stride.
  const double sigma = params_.timing.bridge_heading_sigma_rad_s * gap_s;
  filter_.add_attitude_variance(Eigen::Vector3d::UnitZ(), sigma * sigma);
  // The tilt: the template's rotation is the last stride's; the lost one differed by its
  // timing. A quarter of the template's rotation, at most 20 deg, lets the next stance level
  // the foot from gravity instead of carrying the error into the following swings.
  double rotation = 0.0;
  for (const ImuSample& f : filled_) rotation += f.gyro.norm() * clock_.nominal_dt();
  const double tilt = std::min(0.25 * rotation, 20.0 * std::numbers::pi / 180.0);
  filter_.add_attitude_variance(Eigen::Vector3d::UnitX(), tilt * tilt);
  filter_.add_attitude_variance(Eigen::Vector3d::UnitY(), tilt * tilt);
}

bool PdrCore::drain() {
  while (!backlog_.empty()) {
    const Pending p = backlog_.front();
    backlog_.pop_front();
    if (!p.bridged) {
      bridge_.remember(p.s);
      // Real samples again after bridged ones: the next landing may be off (bridge_landing).
      bridge_seam_ |= seam_ahead_;
      seam_ahead_ = false;
    }
    if (navigate(p.s, p.dt, p.bridged)) return true;
  }
  return false;
}

void PdrCore::check_rate() {
  // From the log's own intervals: the clock clamps steps longer than a gap, so at 10 Hz the
  // integration steps would say 20 Hz.
  if (rate_checked_ || clock_.last_log_step() <= 0) return;
  first_log_steps_.push_back(clock_.last_log_step());
  if (first_log_steps_.size() < 9) return;
  rate_checked_ = true;
  std::nth_element(first_log_steps_.begin(), first_log_steps_.begin() + 4, first_log_steps_.end());
  const double rate = 1.0 / first_log_steps_[4];
  if (rate >= params_.timing.min_rate_hz) return;
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "sample rate %.1f Hz is too low for zero-velocity navigation (at least %.0f Hz: a stance must hold "
                "enough samples to be detected and used)",
                rate, params_.timing.min_rate_hz);
  throw SampleTimeError(buf);
}

bool PdrCore::navigate(const ImuSample& sample, double dt, bool bridged) {
  const std::size_t slot = pushed_ % window_;
  ring_[slot] = Pending{sample, dt, bridged};
  ring_gyro_[slot] = ring_gyro_[slot + window_] = sample.gyro - gyro_bias_;
  ring_accel_[slot] = ring_accel_[slot + window_] = sample.accel - accel_bias_;
  ++pushed_;
  if (pushed_ < static_cast<std::uint64_t>(window_)) return false;
  const std::size_t first = pushed_ % window_;  // oldest sample of the window
  decision_ = detector_->decide(detector_->statistic(&ring_gyro_[first], &ring_accel_[first], 1));
  if (decision_.still && !in_stance_) {
    decision_.still = velocity_consistent_with_rest() || bridge_landing() || velocity_gate_yields(sample.t);
    if (decision_.still) note_landing();
  }

  bool closed = false;
  // The first window's older half is never a window centre: it takes the first decision.
  if (pushed_ == static_cast<std::uint64_t>(window_))
    for (int i = 0; i < window_ / 2; ++i) closed |= process(ring_[i], decision_.still);
  const std::size_t centre = (first + window_ / 2) % window_;
  return process(ring_[centre], decision_.still) || closed;
}

bool PdrCore::finish() {
  if (!aligned_ || pushed_ == 0) return false;
  // A bridged gap just before the end: its footfalls but the last are not reported.
  if (gap_open_) close_gap();
  while (!backlog_.empty()) drain();
  // The newest window/2 samples never became a window centre: decide them with the last
  // decision, which is the best causal estimate there is.
  bool closed = false;
  const std::uint64_t n = std::min<std::uint64_t>(pushed_, window_);
  const std::uint64_t undecided = pushed_ < static_cast<std::uint64_t>(window_) ? n : window_ / 2;
  for (std::uint64_t i = pushed_ - undecided; i < pushed_; ++i) {
    closed |= process(ring_[i % window_], decision_.still);
  }
  if (in_stance_) closed |= close_stance(false);
  pushed_ = 0;
  return closed;
}

bool PdrCore::velocity_consistent_with_rest() const {
  const double gate = params_.detector.velocity_gate_chi2;
  if (gate <= 0) return true;
  Eigen::Matrix3d s = filter_.covariance().block<3, 3>(ErrorStateFilter::kVel, ErrorStateFilter::kVel);
  s.diagonal().array() += params_.filter.zupt_noise_mps * params_.filter.zupt_noise_mps + gate_landing_var_ + swing_integration_var_;
  const Eigen::Vector3d& v = ins_.state().v;
  return v.dot(s.llt().solve(v)) <= gate;
}

bool PdrCore::velocity_gate_yields(double t) {
  const double max_s = params_.detector.velocity_gate_max_s;
  const double last = have_footfall_ ? footfall_.t : stats_.aligned_at_t;
  if (max_s <= 0 || t - last < max_s) return false;
  // The velocity the gate refused is the INS's error now, not the foot's: make the stance
  // update take it as velocity (not as tilt or bias through the cross-covariances).
  if (gate_yield_pending_) return true;  // once per stance (a clipped strike may delay its start)
  const double v2 = ins_.state().v.squaredNorm();
  filter_.add_velocity_variance(v2);
  gate_landing_var_ = std::max(gate_landing_var_, v2);
  gate_yield_pending_ = true;
  return true;
}

bool PdrCore::bridge_landing() {
  // The first landing after a bridged gap: the swing was partly the last stride's, so the
  // INS's velocity is a guess of that size. Take it as velocity, as velocity_gate_yields does,
  // for this one stance only.
  if (!bridge_seam_) return false;
  bridge_seam_ = false;
  filter_.add_velocity_variance(ins_.state().v.squaredNorm());
  return true;
}

void PdrCore::note_landing() {
  // Peak-following with a memory of about ten landings: errors that persist keep the gate
  // open; once the swings land clean again the gate is the filter's own.
  constexpr double kDecayPerLanding = 0.9;
  if (gate_landing_var_ <= 0) return;
  gate_landing_var_ = std::max(kDecayPerLanding * gate_landing_var_, ins_.state().v.squaredNorm());
  const double r = params_.filter.zupt_noise_mps;
  if (gate_landing_var_ < r * r) gate_landing_var_ = 0.0;
}

void PdrCore::apply(const ErrorStateFilter::Vector& dx, bool standing) {
  using F = ErrorStateFilter;
  const Eigen::Vector3d p0 = ins_.state().p;
  const double yaw0 = standing ? yaw_enu_of(ins_.state().q_nb) : 0.0;
  ins_.correct(dx.segment<3>(F::kPos), dx.segment<3>(F::kVel), dx.segment<3>(F::kAtt));
  if (standing) {
    rest_position_correction_ += ins_.state().p - p0;
    rest_heading_correction_ -= wrap_pi(yaw_enu_of(ins_.state().q_nb) - yaw0);  // clockwise
  }
  accel_bias_ += dx.segment<3>(F::kAccelBias);
  gyro_bias_ += dx.segment<3>(F::kGyroBias);
  rolling_height_ += dx(F::kRollingHeight);
}

void PdrCore::inflate_for_clipping(const Pending& p) {
  // A clipped axis under-reports the swing's peak rate by an unknown amount of one sign, so
  // the rotation it hides grows linearly with the clip's length (not as a random walk): the
  // attitude variance along that body axis grows to (sigma * duration)^2. Confining it to
  // the axis matters: the next ZUPT sees the tilt part, and the correlation carries the
  // correction to the heading part, which no ZUPT could observe on its own.
  const double sat = params_.filter.gyro_saturation_rad_s;
  const double s = params_.filter.saturated_rate_sigma_rad_s * p.dt;
  bool any = false;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(p.s.gyro[i]) < sat) {
      clip_run_[i] = 0;
      continue;
    }
    any = true;
    const double n = ++clip_run_[i];
    filter_.add_attitude_variance(ins_.rotation().col(i), s * s * (2.0 * n - 1.0));
  }
  if (any) ++stats_.saturated_samples;
}

bool PdrCore::accel_clipped(const ImuSample& s) const {
  const double sat = params_.filter.accel_saturation_mps2;
  return sat > 0 && s.accel.cwiseAbs().maxCoeff() >= sat;
}

void PdrCore::inflate_for_accel_clipping(const Pending& p, bool clipped) {
  // As for the gyro: the specific force a clip hides has one sign, so the velocity error it
  // leaves grows linearly with the clip's length. Which way is unknown (the clipped axis
  // turns through the strike), hence on every velocity axis.
  if (!clipped) {
    accel_clip_run_ = 0;
    return;
  }
  const double s = params_.filter.saturated_accel_sigma_mps2 * p.dt;
  const double n = ++accel_clip_run_;
  filter_.add_velocity_variance(s * s * (2.0 * n - 1.0));
  ++stats_.accel_saturated_samples;
}

void PdrCore::record_stride_samples(bool on, std::size_t max_samples) {
  record_ = on;
  record_max_ = max_samples;
  if (on) stride_.reserve(std::min<std::size_t>(max_samples, 4096));
}

bool PdrCore::process(const Pending& p, bool still) {
  if (split_pending_) {
    stride_.erase(stride_.begin(), stride_.begin() + stride_split_);
    stride_split_ = 0;
    split_pending_ = false;
  }
  const Eigen::Vector3d gyro = p.s.gyro - gyro_bias_;
  const Eigen::Vector3d accel = p.s.accel - accel_bias_;
  bool closed = false;
  const bool clipped_accel = accel_clipped(p.s);
  if (p.dt > 0) {
    ins_.integrate(prev_gyro_, gyro, prev_accel_, accel, p.dt);
    filter_.propagate(ins_.rotation(), ins_.specific_force_world(), p.dt);
    note_unresolved_motion(accel, p.dt);
    if (params_.filter.gyro_saturation_rad_s > 0) inflate_for_clipping(p);
    if (params_.filter.accel_saturation_mps2 > 0) inflate_for_accel_clipping(p, clipped_accel);
    ++stats_.samples_navigated;
  }
  // A clipped accelerometer is a foot striking the ground, never a still one: the adaptive
  // threshold of a brisk gait could otherwise take it in.
  if (clipped_accel) still = false;
  nav_t_ = p.s.t;
  prev2_accel_ = prev_accel_;
  prev_gyro_ = gyro;
  prev_accel_ = accel;

  if (still && in_stance_ && moving_in_stance(p)) {
    // Slow, not still: the stance ended where the undone window began.
    still = false;
    ++stats_.slow_motions;
    take_back_stance_updates();
    stance_t1_ = std::min(stance_t1_, motion_window_t0_);
  }
  if (still) {
    ++stats_.still_samples;
    const auto& f = params_.filter;
    const double w = gyro.norm();
    // The rolling contact: the foot rolls over its sole, so the sensor moves at h (w_y, -w_x)
    // (error_state_filter.hpp). What that leaves out grows with |w| (the lever arm), and with
    // any acceleration: a foot whose specific force differs from gravity by | |f| - g | is not
    // just rolling, and over the time a slow motion lasts unseen by SHOE (the motion window)
    // it gains that much velocity, which the update must not erase.
    const Eigen::Vector3d w_world = ins_.rotation() * gyro;
    const Eigen::Vector3d roll(w_world.y(), -w_world.x(), 0.0);
    const double accel_dev = std::abs(accel.norm() - ins_.gravity());
    const Eigen::Vector3d sv =
        Eigen::Vector3d::Constant(f.zupt_noise_mps + f.zupt_lever_arm_m * w + params_.detector.stance_motion_window_s * accel_dev);
    const bool rest = stats_.footfalls == 0 || (in_stance_ && p.s.t - stance_t0_ >= f.zaru_min_stance_s);
    // While a walker stands (after the first footfall), every correction fixes drift that
    // happened before: the foot does not move. Counted apart, see Footfall::rest_*.
    const bool standing = rest && stats_.footfalls > 0;
    const ErrorStateFilter::Vector dx = filter_.rolling_contact_update(ins_.state().v, roll, rolling_height_, sv);
    apply(dx, standing);
    note_stance_update(p, dx);
    // Not on bridged samples: they are copies of measured ones (gap_bridge.hpp), and a rest
    // would learn their rate again, as if measured, with the certainty of new data.
    if (f.zaru && rest && !p.bridged) {
      accumulate_rest_rate(p, gyro, standing);
    } else {
      end_rest_rate();
    }
    accumulate_stance(p, gyro, accel);
    swing_integration_var_ = 0.0;
    record(p, true);
  } else {
    end_rest_rate();
    motion_filled_ = 0;
    motion_sum_.setZero();
    record(p, false);
    if (in_stance_) closed = close_stance(true);
  }
  // After any close: a sample that ended a stance belongs to the next stride.
  if (p.bridged) stride_bridged_ = true;
  return closed;
}

bool PdrCore::moving_in_stance(const Pending& p) {
  // The stance's updates keep the velocity at its rolling value; a foot moving slowly pushes
  // them all one way. Their velocity corrections, summed over the last window (after the
  // stance's first convergence), are the velocity the foot gained.
  // Checked once the stance has lasted a window: longer than a walking or running stance,
  // whose rolling ends the rolling contact models, so only a foot that stands and then
  // moves slowly is caught.
  const std::size_t n = motion_ring_.size();
  if (n == 0 || p.s.t - stance_t0_ < params_.detector.stance_motion_window_s) return false;
  return motion_filled_ > 0 && motion_sum_.norm() > params_.detector.stance_max_velocity_mps;
}

void PdrCore::note_stance_update(const Pending& p, const ErrorStateFilter::Vector& dx) {
  const std::size_t n = motion_ring_.size();
  if (n == 0 || p.s.t - stance_t0_ < kStanceSettleS) return;
  MotionStep& slot = motion_ring_[motion_next_];
  if (motion_filled_ == n) motion_sum_ -= slot.dx.segment<3>(ErrorStateFilter::kVel);
  slot = MotionStep{dx, p.s.t};
  motion_sum_ += dx.segment<3>(ErrorStateFilter::kVel);
  motion_next_ = (motion_next_ + 1) % n;
  motion_filled_ = std::min(motion_filled_ + 1, n);
}

void PdrCore::take_back_stance_updates() {
  // The window's updates were wrong (the foot was moving): undo them, state and biases, so
  // the INS carries on with the motion they absorbed (to first order: the propagation in
  // between used the corrected state).
  using F = ErrorStateFilter;
  const std::size_t n = motion_ring_.size();
  F::Vector sum = F::Vector::Zero();
  const std::size_t oldest = (motion_next_ + n - motion_filled_) % n;
  motion_window_t0_ = motion_ring_[oldest].t;
  for (std::size_t i = 0; i < motion_filled_; ++i) sum += motion_ring_[(oldest + i) % n].dx;
  apply(-sum);
  // The velocity is the free-inertial one again over the window: its uncertainty grows as
  // the accelerometer noise says (not by the size of what was given back, which would open
  // the velocity gate to the very motion just found).
  filter_.add_velocity_variance(params_.filter.accel_noise_mps2 * params_.filter.accel_noise_mps2 *
                                params_.detector.stance_motion_window_s);
  motion_filled_ = 0;
  motion_sum_.setZero();
}

void PdrCore::note_unresolved_motion(const Eigen::Vector3d& accel, double dt) {
  // What the samples cannot show, the integration cannot know: a heel strike's burst (tens of
  // m/s^2 for about 10 ms) in a log sampled at 60 Hz without an anti-alias filter is one sample
  // or none, and each swing lands with a velocity error of tenths of a m/s to 1 m/s that no
  // error model of the sensor holds. Its size shows in the second difference of the specific
  // force: a lone sample A between quiet ones is an impulse whose area the step integrals may
  // miss by up to A dt, while the second differences around it are A, -2A, A (6 A^2 in sum of
  // squares), so each step adds (|d2f| dt / sqrt(6))^2. (For a resolved signal the
  // trapezoid's error is dt/12 of the second difference, far less; for content at the Nyquist
  // rate, dt / (2 pi) in rms over the phase. The simulated walks below keep the same footfalls
  // for factors 0.3 to 0.45, and lose 20-36 from 1/6 down.) Summed over the swing, it widens
  // only the velocity gate (velocity_consistent_with_rest), not the filter: a landing whose
  // velocity is off by what the sampling hides is a landing, and the stance update then takes
  // that velocity with the filter's own weights. Every shared log (200 Hz and above) and every
  // simulated walk at 100 Hz and above, or averaged at 60 Hz, keeps its footfalls; simulated
  // `short` at 60 Hz point-sampled (8 seeds) missed 20 footfalls before, 3 now.
  swing_integration_var_ += (accel - 2.0 * prev_accel_ + prev2_accel_).squaredNorm() * (dt * dt / 6.0);
}

void PdrCore::record(const Pending& p, bool still) {
  if (!record_) return;
  if (stride_.size() >= record_max_) {
    ++samples_not_recorded_;
    return;
  }
  stride_.push_back(NavigatedSample{p.s, ins_.state().q_nb, still});
}

void PdrCore::accumulate_rest_rate(const Pending& p, const Eigen::Vector3d& gyro, bool standing) {
  // Only the vertical rate: a tilting creep shows in the accelerometers, so the ZUPT's tilt
  // coupling already tells it from bias; a turn about the vertical shows nowhere else.
  const Eigen::Vector3d up_body = ins_.rotation().row(2).transpose();
  const double w_up = up_body.dot(gyro);
  RestRateBlock& b = rest_block_;
  if (b.n == 0) b.t0 = p.s.t;
  ++b.n;
  b.sum += w_up;
  b.sum_sq += w_up * w_up;
  const auto& f = params_.filter;
  // A block is weighted by its scatter (a creeping foot's blocks count less), so the scatter
  // must be a usable variance. Two rules keep a chance low scatter from taking over a rest:
  // - samples enough: the sample variance of n readings is off by sqrt(2 / (n - 1)), 33 % at
  //   20 (0.1 s at 200 Hz) but 63 % at 6 (0.1 s at 60 Hz); a slow log's blocks are longer;
  // - no block below the rest's median block variance (the standing foot's noise): a block
  //   of white noise that came out quiet by chance is not more accurate.
  // Weighting each block by its own scatter alone, one quiet 60-Hz block (its sd 0.25 deg/s
  // where the noise is 0.54, and its mean +0.33 deg/s) moved a rest's vertical bias by
  // 0.05 deg/s; over twelve simulated walks the bias came out 0.039 deg/s rms off, where the
  // rest's plain mean is off by 0.023 (the white noise over the rest).
  if (p.s.t - b.t0 < f.zaru_block_s || b.n < kZaruMinBlockSamples) return;
  const double mean = b.sum / b.n;
  const double var = std::max(0.0, b.sum_sq - b.sum * mean) / (b.n - 1);
  if (rest_block_variances_.size() == kZaruVarianceMemory) rest_block_variances_.erase(rest_block_variances_.begin());
  rest_block_variances_.push_back(var);
  median_scratch_ = rest_block_variances_;
  const auto mid = median_scratch_.begin() + static_cast<std::ptrdiff_t>(median_scratch_.size() / 2);
  std::nth_element(median_scratch_.begin(), mid, median_scratch_.end());
  const double scatter = std::sqrt(std::max(var, *mid) / b.n);
  apply(filter_.zero_yaw_rate_update(mean, up_body, std::max(f.zaru_noise_rad_s, scatter)), standing);
  b = RestRateBlock{};
}

void PdrCore::end_rest_rate() {
  rest_block_ = RestRateBlock{};
  rest_block_variances_.clear();
}

void PdrCore::accumulate_stance(const Pending& p, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel) {
  if (!in_stance_) {
    in_stance_ = true;
    if (gate_yield_pending_) ++stats_.gate_yields;
    gate_yield_pending_ = false;
    stance_n_ = 0;
    stance_mag_n_ = 0;
    stance_t0_ = p.s.t;
    stance_f_.setZero();
    stance_m_.setZero();
    stance_wz_ = 0.0;
  }
  ++stance_n_;
  stance_t1_ = p.s.t;
  stance_f_ += accel;
  stance_wz_ += gyro.z();
  if (p.s.has_mag) {
    stance_m_ += p.s.mag;
    ++stance_mag_n_;
  }
  stance_end_ = ins_.state();
}

bool PdrCore::close_stance(bool next_stride) {
  in_stance_ = false;
  if (stance_t1_ - stance_t0_ < params_.detector.min_stance_s) return false;
  if (record_) {
    // The sample that ended the stance was already recorded: it opens the next stride.
    stride_split_ = stride_.size() - (next_stride && !stride_.empty() && !stride_.back().stance ? 1 : 0);
    split_pending_ = true;
  }

  Footfall& ff = footfall_;
  const Eigen::Vector3d previous_position = have_footfall_ ? ff.position : Eigen::Vector3d::Zero();
  const double previous_t = have_footfall_ ? ff.t : stats_.aligned_at_t;
  ff.index = stats_.footfalls;
  ff.t = stance_t1_;
  ff.stance_start_t = stance_t0_;
  ff.stance_samples = stance_n_;
  ff.bridged = stride_bridged_;
  bridge_seam_ = false;
  if (stride_bridged_) ++stats_.bridged_footfalls;
  stride_bridged_ = false;
  bridge_.note_footfall(ff.t);
  ff.position = stance_end_.p;
  ff.velocity = stance_end_.v;
  ff.attitude = stance_end_.q_nb;
  ff.step = ff.position - previous_position;
  const double yaw = yaw_enu_of(stance_end_.q_nb);
  ff.heading_rad = compass_of(yaw);
  ff.heading_increment_rad = -wrap_pi(yaw - last_yaw_enu_);
  last_yaw_enu_ = yaw;
  ff.dt_since_last = ff.t - previous_t;
  ff.turn_rate_rad_s = ff.dt_since_last > 0 ? ff.heading_increment_rad / ff.dt_since_last : 0.0;
  ff.gyro_z_rad_s = stance_wz_ / stance_n_;
  ff.mean_specific_force = stance_f_ / stance_n_;
  tilt_from_specific_force(ff.mean_specific_force, ff.accel_roll_rad, ff.accel_pitch_rad);
  ff.has_mag = stance_mag_n_ > 0;
  ff.mean_mag = ff.has_mag ? Eigen::Vector3d(stance_m_ / stance_mag_n_) : Eigen::Vector3d::Zero();
  const auto& p = filter_.covariance();
  ff.position_covariance = p.block<3, 3>(ErrorStateFilter::kPos, ErrorStateFilter::kPos);
  ff.heading_variance = p(ErrorStateFilter::kAtt + 2, ErrorStateFilter::kAtt + 2);
  ff.gyro_bias = gyro_bias_;
  ff.gyro_bias_covariance = p.block<3, 3>(ErrorStateFilter::kGyroBias, ErrorStateFilter::kGyroBias);
  ff.accel_bias = accel_bias_;
  ff.rolling_height_m = rolling_height_;
  ff.rest_position_correction = rest_position_correction_;
  ff.rest_heading_correction_rad = rest_heading_correction_;
  rest_position_correction_.setZero();
  rest_heading_correction_ = 0.0;

  if (stats_.footfalls == 0) stats_.first_footfall_gyro_bias_rad_s = gyro_bias_;
  stats_.distance_m += ff.step.head<2>().norm();
  ++stats_.footfalls;
  have_footfall_ = true;
  return true;
}

}  // namespace pdrnav
