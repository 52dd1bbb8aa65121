#include "pdrnav/hde/heading_drift_eliminator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "pdrnav/sdk/angles.hpp"

namespace pdrnav::hde {
namespace {

using angles::wrap_pi;
using angles::wrap_two_pi;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The host refuses a sigma below 0.01 deg (docs/plugin-guide.md); a filter this sure is
// wrong anyway.
constexpr double kMinVariance = (0.02 * kDeg) * (0.02 * kDeg);
// Below this the host's fused heading is what our last correction made it.
constexpr double kOverrideTolerance = 1e-6;

double sq(double x) { return x * x; }

std::string format(const char* fmt, double a, double b = 0.0) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

}  // namespace

HeadingDriftEliminator::HeadingDriftEliminator(const HdeParams& p)
    : p_(p),
      filter_(p.filter),
      confirmed_(p.filter),
      detector_(p.leg),
      grid_(DominantDirectionsParams{p.grid_rad, p.max_leg_error_rad, p.learn_legs, 8}) {}

void HeadingDriftEliminator::seed(double fused_heading_rad, double variance_rad2) {
  if (std::isfinite(fused_heading_rad) && variance_rad2 >= 0.0) pending_seed_ = {fused_heading_rad, variance_rad2};
}

void HeadingDriftEliminator::set_active(bool active) {
  active_ = active;
  // The magnetometer's offset, and what its readings are worth, belong to the disturbance
  // where this activation began.
  filter_.forget_offset();
  confirmed_.forget_offset();
  mag_noise_.reset();
  shadow_offset_.reset();
  if (active) {
    // ... unless this disturbance was measured in shadow (shadow_mag_noise_): then the weight
    // carries on from what the straights before showed, and the offset starts from what they
    // said against the host's heading, which the seed hands over.
    ShadowMagNoise& sh = shadow_mag_noise_;
    if (sh.estimate.ready()) {
      mag_noise_ = sh.estimate;
      mag_noise_.break_run();
      mag_noise_reference_ = sh.reference;
      mag_calibration_ = sh.calibration;
      shadow_offset_ = {wrap_pi(sh.reference + sh.offset), sh.offset_variance};
    }
    sh = ShadowMagNoise{};
  }
  reset_leg();
  // The run is kept (PDR-frame strides, whoever steers): it may carry into the activation
  // (anchor_), and the seed restarts the detector when it does not.
  leg_fit_id_.reset();  // its leg went with the detector's run
  last_output_.reset();
  if (!active) pending_seed_.reset();
}

void HeadingDriftEliminator::follow_host(const FootfallInput& in) {
  filter_.follow(wrap_pi(in.fused_heading_rad - in.pdr_heading_rad), in.fused_heading_variance_rad2);
  filter_.follow_drift(in.host_drift_rad_s, in.host_drift_variance);
}

void HeadingDriftEliminator::reset_leg() {
  leg_state_ = LegState::none;
  leg_counted_ = false;
  filter_.end_leg();
  confirmed_ = filter_;
  if (p_.mode == Mode::straight_path) refusals_in_row_ = 0;
  // Strides walked before now were measured against another correction: never use them.
  if (!detector_.run().empty()) next_live_ = next_confirmed_ = detector_.run().back().id + 1;
}

// The run the detector just ended. On a curve the live filter is taken back to the
// confirmed one, after that has measured the ended leg's strides up to where it began to bend.
void HeadingDriftEliminator::end_leg(LegBreak why, double t) {
  const auto& ended = detector_.ended_leg();
  if (why == LegBreak::curve) {
    curve_cooldown_ = true;
    if (!detector_.run().empty()) after_curve_run_ = detector_.run().front().id;
    const double k = std::abs(detector_.curvature_rad_m());
    cooldown_length_m_ = k > 0.0 ? std::min(p_.leg.curvature_window_m, p_.leg.spread_rad / k)
                                 : p_.leg.curvature_window_m;
    if (!ended.empty()) grid_.withdraw(ended.front().id);
    if (filter_.has_leg() && !ended.empty()) {
      // Only a straight part that is a leg by itself (window_strides) is kept: a hinge a few
      // strides in is as likely the noise of a curve that bent from the start.
      const long last_straight = bend_start(ended);
      if (last_straight + 1 >= static_cast<long>(p_.leg.window_strides))
        for (long i = 0; i <= last_straight; ++i)
          if (ended[i].id >= next_confirmed_) measure(confirmed_, ended[i], t, nullptr);
      filter_ = confirmed_;
      ++stats_.legs_taken_back;
      taken_back_now_ = true;
    }
  } else if (why != LegBreak::none) {
    curve_cooldown_ = false;
  }
  leg_state_ = LegState::none;
  leg_counted_ = false;
  filter_.end_leg();
  confirmed_ = filter_;
  if (p_.mode == Mode::straight_path) refusals_in_row_ = 0;
  // The new run's strides are new to both filters.
  if (!detector_.run().empty()) next_live_ = next_confirmed_ = detector_.run().front().id;
}

HdeOutput HeadingDriftEliminator::on_footfall(const FootfallInput& in) {
  HdeOutput out;
  ++stats_.footfalls;
  last_event_.clear();
  taken_back_now_ = false;

  // White heading noise since the last footfall: the gyro's angle random walk, at most what
  // the PDR's own variance grew by (a ZUPT does not observe heading), plus the turn term. Not
  // all of the PDR's growth: its gyro noise is inflated for the stance updates, and its bias
  // uncertainty is the drift that d models; as white noise here they let c forget within a
  // minute what the handover or the last leg fixed (docs/hde.md, stop 26).
  const double pdr_growth = started_ ? std::max(0.0, in.pdr_heading_variance_rad2 - last_pdr_variance_) : 0.0;
  double q = std::min(pdr_growth, p_.heading_noise_rad2_s * std::max(0.0, in.dt_s));
  last_pdr_variance_ = in.pdr_heading_variance_rad2;
  q += sq(p_.turn_noise_fraction * in.motion_heading_increment_rad);
  // The PDR's drift is (true - estimated) vertical bias; when its estimate rises by b, the
  // residual that d compensates falls by b (d = dc/dt and c is minus the PDR's error).
  double dd = 0.0;
  if (p_.follow_pdr_bias && std::isfinite(in.pdr_vertical_gyro_bias_rad_s)) {
    if (have_bias_) dd = -(in.pdr_vertical_gyro_bias_rad_s - last_bias_);
    last_bias_ = in.pdr_vertical_gyro_bias_rad_s;
    have_bias_ = true;
  }
  started_ = true;

  // Did the host apply what we said last time? If not, another aid steered it.
  bool overridden = false;
  if (active_ && last_output_) {
    const double expected = *last_output_ - (in.fused_absolute ? in.rest_heading_correction_rad : 0.0);
    overridden = std::abs(wrap_pi(in.fused_heading_rad - (in.pdr_heading_rad + expected))) > kOverrideTolerance;
  }

  // A rest measured the PDR's bias, so its drift is now what its own variance says; but only
  // the bias: walking adds drift no rest sees (the gyros' scale and misalignment under the
  // swing's rotations), and strides measured since the last rest saw it. So the rest is taken
  // as a measurement of the residual (0, the PDR's variance) only where no stride was: there
  // the shift below keeps a residual the filter never saw, and after the PDR removed that
  // drift it was applied the other way (open hall: -114 deg/h after a stand, 15 deg of
  // heading). Where strides measured it, the shift carries their knowledge across the rest.
  const double bias_var = in.pdr_vertical_gyro_bias_variance;
  const bool rest_measures = p_.rest_drift_update && active_ && in.rest && std::isfinite(bias_var) &&
                             bias_var > 0.0 && stats_.strides_used == strides_at_rest_;
  if (in.rest) strides_at_rest_ = stats_.strides_used;
  const double direction = std::atan2(in.step_east_m, in.step_north_m);
  const double length = std::hypot(in.step_east_m, in.step_north_m);
  const double q_offset = sq(p_.mag_offset_walk_rad_sqrt_m) * length;
  for (DriftFilter* f : {&filter_, &confirmed_, &leg_fit_, anchor_ ? &anchor_->filter : nullptr}) {
    if (!f) continue;
    if (f == &confirmed_ && !filter_.has_leg()) continue;
    if (f == &leg_fit_ && !leg_fit_id_) continue;
    f->predict(in.dt_s, q, q_offset);
    f->shift_drift(dd);
    // The PDR corrected its own past while the walker stood: the fused heading must not jump.
    f->shift_correction(-in.rest_heading_correction_rad);
    if (rest_measures) f->observe_drift(0.0, bias_var);
  }

  const LegBreak brk =
      detector_.add(in.t_s, direction, length, in.dt_s, in.rest, filter_.drift_rad_s(), filter_.drift_variance());

  if (!active_) {
    follow_host(in);
    reset_leg();
    update_turn_reference();
    if (p_.mode == Mode::grid && p_.learn_in_shadow) {
      update_grid_reference(in);
      if (brk != LegBreak::none) end_leg(brk, in.t_s);  // a curve's leg is withdrawn
      offer_for_learning(in);
    }
    update_anchor(in);
    observe_magnetometer_in_shadow(in);
    out.state = HdeState::shadow;
    out.status = "shadow: following the host";
    last_output_.reset();
    fill_values(in, out);
    return out;
  }
  if (pending_seed_) {
    filter_.follow(wrap_pi(pending_seed_->first - in.pdr_heading_rad), pending_seed_->second);
    reset_leg();
    if (!carry_run_from_anchor(in.t_s)) detector_.reset();
    pending_seed_.reset();
    anchor_.reset();
  } else if (overridden) {
    follow_host(in);
    reset_leg();
    detector_.reset();
    ++stats_.overridden;
    last_event_ = "another aid steered: following it";
  }

  if (p_.mode == Mode::grid) {
    grid_step(in, out, brk);
  } else {
    straight_path_step(in, out, brk);
    observe_magnetometer(in);
  }
  update_turn_reference();

  if (out.has_correction) {
    out.correction_rad = filter_.correction_rad();
    out.variance_rad2 = std::max(kMinVariance, filter_.correction_variance_rad2());
    last_output_ = out.correction_rad;
  } else {
    last_output_.reset();
  }
  fill_values(in, out);
  return out;
}

// The next turn test against a drift no stride of its window has told: the confirmed
// filter's while a leg or stretch is held (it measures a stride only a window after it), else
// the filter's, which no stride measures between them; in shadow that is the drift it follows
// (the host's, or a drift_from instance's). The run's first stride's drift, the detector's
// own reference, was the prior's at a door (0 +- 80 deg/h), and in shadow it hid a tunnel's
// bend behind a drift of 150 deg/h for 300 m and more (tunnel-turn-in seed 6).
void HeadingDriftEliminator::update_turn_reference() {
  const DriftFilter& ref = filter_.has_leg() ? confirmed_ : filter_;
  detector_.update_reference_drift(ref.drift_rad_s(), ref.drift_variance());
}

// Inactive: the anchor is the footfall of the run where the host's absolute heading had its
// smallest variance, the latest of those within 1 % of it: every footfall while the host's
// fixes hold its variance level (a clean magnetometer), none once it coasts and the variance
// grows. Not our own prediction of it: a coasting host predicts from the same gyros, only with
// its own drift model, and may be surer of it than it should be (the magnetometer's filter
// lets its bias wander by 0.36 deg/h per sqrt(s), a tunnel's drift moved by 100 deg/h).
void HeadingDriftEliminator::update_anchor(const FootfallInput& in) {
  const auto& run = detector_.run();
  if (!p_.run_from_last_fix || run.empty()) {
    anchor_.reset();
    return;
  }
  if (anchor_ && anchor_->run != run.front().id) anchor_.reset();
  // A host steered by an instance that says its drift (drift_from) is held by strides, not
  // fixed: its variance stays level while it snaps the start of a bend it has not found yet,
  // and the anchor would keep that heading (tunnel-turn-in seed 6: 1-2 deg). Its heading and
  // drift are handed over at the seed instead.
  if (std::isfinite(in.host_drift_rad_s)) {
    anchor_.reset();
    return;
  }
  if (!in.fused_absolute) return;
  if (anchor_ && in.fused_heading_variance_rad2 > 1.01 * anchor_->host_variance) return;
  // filter_ follows the host at this footfall.
  anchor_ = Anchor{filter_, run.front().id, run.back().id, in.fused_heading_variance_rad2};
}

// At a seed (after the filter has followed it), if the run the anchor belongs to is still
// under way, it carries on from the anchor, as if the mode had been active since that fix; false
// if it does not (the detector then restarts). Straight-path: the filter starts from
// the anchor, and the run's strides from a curvature window before the anchor's on are
// measured as the stretch's once the run is long enough (not all of a long approach: they
// would tell the direction through a drift rate taken as constant over the whole run, and
// after a 300-m approach that was 5 % max on three seeds of eight); the magnetometer's offset
// starts from here. Grid mode, with the grid still to be learnt: the output starts from the
// seed as always (it follows the host until the grid is known), but the leg that learns the
// grid is fitted from the anchor.
bool HeadingDriftEliminator::carry_run_from_anchor(double t) {
  const auto& run = detector_.run();
  if (!anchor_ || run.empty() || anchor_->run != run.front().id) return false;
  const auto at = std::find_if(run.begin(), run.end(), [&](const LegStride& s) { return s.id == anchor_->stride; });
  if (at == run.end()) return false;
  if (p_.mode == Mode::straight_path) {
    filter_ = anchor_->filter;
    filter_.forget_offset();
    reset_leg();
    // A stretch starts with a curvature window of strides measured at once; so does this one,
    // ending at the anchor.
    const auto first = std::find_if(run.begin(), at, [&](const LegStride& s) {
      return at->distance_m - s.distance_m <= p_.leg.curvature_window_m;
    });
    next_live_ = next_confirmed_ = first->id;
  } else {
    if (grid_.known()) return false;
    leg_fit_ = anchor_->filter;
    leg_fit_.start_leg_from_stride(at->direction_rad, sq(p_.leg.stride_sigma_rad), t - at->t_s);
    leg_fit_id_ = run.front().id;
    leg_fit_next_ = anchor_->stride + 1;
  }
  last_event_ = "straight run carried from the last absolute heading";
  return true;
}

void HeadingDriftEliminator::update_grid_reference(const FootfallInput& in) {
  if (p_.building_heading_rad && in.fused_absolute) {
    if (grid_.source() != GridSource::configured) {
      grid_.set_reference(*p_.building_heading_rad, GridSource::configured, true);
      reset_leg();
      last_event_ = "building heading configured";
    }
    return;
  }
  // A grid learned in a frame relative to the start means nothing once the heading is absolute.
  if (grid_.known() && grid_.absolute_frame() != in.fused_absolute) {
    grid_.forget();
    reset_leg();
    last_event_ = "heading frame changed: relearning the grid";
  }
}

// A leg's direction for learning the grid. The heading is best known where the leg began (at
// the door, the magnetometer's last fix) and drifts along it; a mean over the leg would take
// the drift of its middle into the grid (a 120-m corridor at 150 deg/h: 1.7 deg). So a copy
// of the filter, taken while it follows the host, fits the leg's direction together with the
// drift along it (theta = psi + c - d age, DriftFilter): theta is the direction at the leg's
// start, with the host's variance of then and what the fitted drift leaves uncertain.
void HeadingDriftEliminator::offer_for_learning(const FootfallInput& in) {
  if (!detector_.straight() || curve_cooldown_) {
    leg_fit_id_.reset();
    return;
  }
  const auto& run = detector_.run();
  const double r = sq(p_.leg.stride_sigma_rad);
  if (leg_fit_id_ != run.front().id) {
    leg_fit_ = filter_;
    leg_fit_.start_leg_from_stride(run.front().direction_rad, r, in.t_s - run.front().t_s);
    leg_fit_id_ = run.front().id;
    leg_fit_next_ = run.front().id + 1;
  }
  for (const LegStride& s : run) {
    if (s.id < leg_fit_next_) continue;
    leg_fit_.update(s.direction_rad, r, in.t_s - s.t_s);
    leg_fit_next_ = s.id + 1;
  }
  const double variance = sq(p_.path_sigma_rad) + leg_fit_.covariance()(2, 2);
  if (grid_.offer_leg(run.front().id, leg_fit_.theta_rad(), variance, in.fused_absolute)) {
    last_event_ = "grid learned";
    leg_fit_id_.reset();
    return;
  }
  // Where the heading is absolute (the magnetometer's fix at the door), one long straight leg
  // is a corridor of the building: an entrance hall's diagonal is shorter than first_leg_m.
  // Waiting for a second direction would let the heading drift along it unchecked (a 180-m
  // hospital corridor at 200 deg/h: 6 deg). Its direction, with the walker's path scatter,
  // must be good to half of max_leg_error_deg (1 sigma), or the later legs would lie at the
  // edge of the grid's tolerance.
  if (in.fused_absolute && p_.first_leg_m > 0.0 && run.back().distance_m >= p_.first_leg_m &&
      variance <= sq(p_.max_leg_error_rad / 2.0)) {
    grid_.set_reference(leg_fit_.theta_rad(), GridSource::first_leg, true);
    last_event_ = "grid from one long leg";
    leg_fit_id_.reset();
  }
}

void HeadingDriftEliminator::grid_step(const FootfallInput& in, HdeOutput& out, LegBreak brk) {
  update_grid_reference(in);
  if (brk != LegBreak::none) {
    // A leg that turns out to bend is taken back to what its strides before the bend said.
    end_leg(brk, in.t_s);
    if (taken_back_now_) last_event_ = "curve: snap taken back";
  }
  if (curve_cooldown_ && detector_.straight() && detector_.run().back().distance_m >= cooldown_length_m_)
    curve_cooldown_ = false;
  if (!grid_.known()) {
    follow_host(in);
    leg_state_ = LegState::none;
    offer_for_learning(in);
    if (!grid_.known()) {
      out.state = HdeState::learning;
      out.not_ready = out.calibrating = true;
      out.status = "learning the building grid (" + std::to_string(grid_.candidates()) + " straight legs)";
      return;
    }
  }
  if (detector_.straight()) {
    const auto& run = detector_.run();
    if (run.front().id != leg_id_) {
      leg_state_ = LegState::none;
      leg_counted_ = false;
      leg_id_ = run.front().id;
    }
    if (curve_cooldown_) {
      if (last_event_.empty()) last_event_ = "after a curve: waiting for a longer straight";
    } else if (leg_state_ == LegState::none || leg_state_ == LegState::off_grid) {
      classify_leg(in.t_s, out);
    } else if (leg_state_ == LegState::applied) {
      feed_leg(in.t_s, out);
    }
  }

  out.has_correction = true;
  out.degraded = suspended_;
  const bool on_leg = detector_.straight();
  std::string what;
  if (suspended_ && (!on_leg || leg_state_ != LegState::lined_up)) {
    out.state = HdeState::suspended;
    what = "not rectilinear: not correcting (" + std::to_string(lined_up_in_row_) + "/" +
           std::to_string(p_.resume_legs) + " legs lined up)";
  } else if (!on_leg || leg_state_ == LegState::none || leg_state_ == LegState::done) {
    out.state = taken_back_now_ ? HdeState::curve_taken_back : HdeState::tracking;
    what = !on_leg                            ? "tracking (no straight leg)"
           : leg_state_ == LegState::done     ? "tracking (the leg left its line)"
                                              : "tracking (straight, not a leg yet)";
  } else if (leg_state_ == LegState::applied) {
    out.state = HdeState::snapping;
    what = format("snapping to %.1f deg (leg %+.1f deg)", leg_direction_rad_ / kDeg, leg_offset_rad_ / kDeg);
  } else if (leg_state_ == LegState::off_grid) {
    out.state = HdeState::off_grid;
    what = format("off grid (%+.1f deg from %.1f): left alone", leg_offset_rad_ / kDeg, leg_direction_rad_ / kDeg);
  } else if (leg_state_ == LegState::refused) {
    out.state = HdeState::refused;
    what = format("refused: leg %+.1f deg off %.1f, beyond the gate", leg_offset_rad_ / kDeg,
                  leg_direction_rad_ / kDeg);
  } else {  // lined up while suspended
    out.state = HdeState::suspended;
    what = "not rectilinear: leg lined up (" + std::to_string(lined_up_in_row_) + "/" +
           std::to_string(p_.resume_legs) + ")";
  }
  out.status = last_event_.empty() ? what : last_event_ + "; " + what;
}

void HeadingDriftEliminator::count_miss(const std::string& why) {
  if (++misses_in_row_ < p_.max_refusals) return;
  suspended_ = true;
  lined_up_in_row_ = 0;
  ++stats_.suspensions;
  last_event_ = why;
}

void HeadingDriftEliminator::classify_leg(double t, HdeOutput& out) {
  const auto& run = detector_.run();
  const double n = static_cast<double>(run.size());
  double mean = 0.0, age = 0.0;
  for (const LegStride& s : run) {
    mean += s.direction_rad;
    age += t - s.t_s;
  }
  mean /= n;
  age /= n;
  const DominantDirections::Nearest near = grid_.nearest(mean + filter_.correction_at(age));
  leg_direction_rad_ = near.direction_rad;
  leg_offset_rad_ = near.offset_rad;
  if (std::abs(near.offset_rad) > p_.max_leg_error_rad) {
    // Left alone. A leg off the grid is as much a sign of a non-rectilinear area as a
    // refused one: in a row they suspend the corrections, so that an open hall's occasional
    // diagonal that happens to line up is not snapped. It counts once it has twice the
    // strides that make a leg: the pieces of a tight curve (a 30-m radius turns 2.5 deg a
    // stride) pass as legs for a few strides before the spread or the curve test ends them,
    // and three of them in one round promenade suspended a rectilinear building's HDE for
    // good (config/scenarios/mall.yaml: lost lock, 7.5 deg of heading by the exit).
    if (!leg_counted_ && run.size() >= 2 * p_.leg.window_strides) {
      ++stats_.legs_off_grid;
      leg_counted_ = true;
      if (suspended_)
        lined_up_in_row_ = 0;
      else
        count_miss(std::to_string(p_.max_refusals) + " legs in a row off the grid or refused");
    }
    leg_state_ = LegState::off_grid;
    return;
  }
  // The snap's innovation against the filter's own uncertainty at the leg's mean time plus
  // the leg's: path scatter and the strides' noise averaged.
  const double nu = -near.offset_rad;
  const double S = filter_.correction_variance_at(age) + sq(p_.path_sigma_rad) + sq(p_.leg.stride_sigma_rad) / n;
  if (suspended_) {
    ++lined_up_in_row_;
    leg_counted_ = true;
    if (lined_up_in_row_ < p_.resume_legs) {
      leg_state_ = LegState::lined_up;
      return;
    }
    // The building lines up again: resume, admitting as much heading error as this leg shows
    // (the filter, not the building, is the suspect after a long suspension).
    suspended_ = false;
    misses_in_row_ = lined_up_in_row_ = 0;
    if (nu * nu > sq(p_.gate_sigmas) * S) filter_.inflate_correction_variance(nu * nu);
    last_event_ = "lined up again: resumed";
  } else if (nu * nu > sq(p_.gate_sigmas) * S) {
    leg_state_ = LegState::refused;
    ++stats_.refusals;
    out.rejected = true;
    count_miss(std::to_string(p_.max_refusals) + " legs in a row refused or off the grid");
    return;
  }
  // Both filters measure the leg against the dominant direction, with the walker's path
  // scatter as its prior; the leg as a whole passed the gate, so its strides go in ungated.
  filter_.start_leg(near.direction_rad, sq(p_.path_sigma_rad));
  confirmed_ = filter_;
  next_live_ = next_confirmed_ = run.front().id;
  leg_state_ = LegState::applied;
  misses_in_row_ = 0;
  ++stats_.legs_snapped;
  for (const LegStride& s : run) {
    filter_.update(s.direction_rad, sq(p_.leg.stride_sigma_rad), t - s.t_s);
    next_live_ = s.id + 1;
    ++stats_.strides_used;
  }
  out.measured = true;
  feed_leg(t, out);
}

void HeadingDriftEliminator::straight_path_step(const FootfallInput& in, HdeOutput& out, LegBreak brk) {
  if (brk != LegBreak::none) {
    // On a bend the live filter forgets the strides it took within a curvature window of it;
    // a stretch that ends straight (a stop, a turn) keeps everything.
    end_leg(brk, in.t_s);
    last_event_ =
        brk == LegBreak::curve ? "curve: stretch ended" : std::string("stretch ended (") + to_string(brk) + ")";
  }
  // A stretch is a run that has stayed straight over a whole curvature window (a bend looks
  // straight over a few strides). The run that follows a bend's break may begin on more of
  // the bend: the break came when the fitted turn got significant, not where the bend ends,
  // and up to spread/k of it (cooldown_length_m_) can pass as straight. Those strides would
  // enter the stretch as drift (tunnel seed 8: the last 26 m of a 400-m bend, 3.5 deg, read
  // as -55 deg/h of drift and a heading 4 deg off). So that run's stretch leaves them out.
  const auto& run = detector_.run();
  const double skip_m = !run.empty() && run.front().id == after_curve_run_ ? cooldown_length_m_ : 0.0;
  if (detector_.straight() && run.back().distance_m >= std::max(skip_m, p_.leg.curvature_window_m)) {
    if (!filter_.has_leg()) {
      std::uint64_t first = run.front().id;
      for (const LegStride& s : run) {
        if (s.distance_m - s.length_m >= skip_m) break;
        first = s.id + 1;
      }
      next_live_ = next_confirmed_ = std::max(next_live_, first);
      confirmed_ = filter_;
    }
    feed_leg(in.t_s, out);
  }
  out.has_correction = true;
  std::string what;
  if (filter_.has_leg()) {
    out.state = HdeState::snapping;
    what = format("straight stretch at %.1f deg", wrap_two_pi(filter_.theta_rad()) / kDeg);
  } else {
    out.state = taken_back_now_ ? HdeState::curve_taken_back : HdeState::tracking;
    what = "tracking (no straight stretch)";
  }
  out.status = last_event_.empty() ? what : last_event_ + "; " + what;
}

// The current leg's strides into the filters: the live one every stride not yet measured, the
// confirmed one those with enough straight walking after them.
void HeadingDriftEliminator::feed_leg(double t, HdeOutput& out) {
  const auto& run = detector_.run();
  for (const LegStride& s : run) {
    if (s.id < next_live_) continue;
    next_live_ = s.id + 1;
    if (!measure(filter_, s, t, &out)) {
      if (p_.mode == Mode::grid) {
        // The walker left the corridor's line: the leg is over; what it measured stands.
        confirmed_ = filter_;
        filter_.end_leg();
        leg_state_ = LegState::done;
      } else {
        last_event_ = "strides off the stretch: stretch ended";
        filter_ = confirmed_;
        ++stats_.legs_taken_back;
        taken_back_now_ = true;
        filter_.end_leg();
        confirmed_ = filter_;
        refusals_in_row_ = 0;
        next_live_ = next_confirmed_ = run.back().id + 1;
      }
      return;
    }
  }
  const double s_end = run.back().distance_m;
  for (const LegStride& s : run) {
    if (s.id < next_confirmed_) continue;
    if (s_end - s.distance_m < p_.leg.curvature_window_m) break;
    next_confirmed_ = s.id + 1;
    measure(confirmed_, s, t, nullptr);
  }
}

// One stride into a filter, gated against it. out is null for the confirmed filter (no
// statistics). False when the live filter refuses it (grid) or has refused max_refusals in a
// row (straight-path).
bool HeadingDriftEliminator::measure(DriftFilter& f, const LegStride& s, double t, HdeOutput* out) {
  const double age = t - s.t_s;
  const double r = sq(p_.leg.stride_sigma_rad);
  if (!f.has_leg()) {  // straight-path: the stretch's direction starts at its first stride
    f.start_leg_from_stride(s.direction_rad, r, age);
    if (out) ++stats_.legs_snapped;
    return true;
  }
  const double nu = f.innovation(s.direction_rad, age);
  if (nu * nu > sq(p_.gate_sigmas) * f.innovation_variance(r, age)) {
    if (!out) return true;
    if (p_.mode == Mode::grid) return false;
    ++stats_.refusals;
    out->rejected = true;
    return ++refusals_in_row_ < p_.max_refusals;
  }
  f.update(s.direction_rad, r, age);
  if (out) {
    if (p_.mode == Mode::straight_path) refusals_in_row_ = 0;
    ++stats_.strides_used;
    out->measured = true;
  }
  return true;
}

// The magnetic heading relative to the PDR's, z = m - psi = c + b, into both filters (the
// confirmed one while it exists, so that a stretch taken back keeps them). The offset b is the
// local disturbance's mean: learnt from the first headings after activation, when c is the
// handed-over heading (an absolute one at a tunnel portal), then held by the stretches, so that
// through a bend, where no stretch says anything, z tells how the heading turned. The rails'
// pattern (several degrees, tens of metres long) averages out over the strides; the gate
// refuses only a gross reading (at the default weight, over ~120 deg off).
void HeadingDriftEliminator::observe_magnetometer(const FootfallInput& in) {
  if (!p_.use_magnetometer || !std::isfinite(in.mag_heading_rad)) return;
  if (in.mag_calibration != mag_calibration_) {
    filter_.forget_offset();
    confirmed_.forget_offset();
    mag_noise_.reset();
    shadow_offset_.reset();
    mag_calibration_ = in.mag_calibration;
  }
  const double z = wrap_pi(in.mag_heading_rad - in.pdr_heading_rad);
  const double r = mag_variance(mag_noise_);
  // While a stretch holds the heading, the live filter's residual is the structure's field:
  // what the weight is measured from (magnetic_noise_estimate.hpp).
  const bool measure_noise = p_.mag_sigma_measured && filter_.has_leg() && filter_.has_offset();
  if (!measure_noise) mag_noise_.break_run();
  for (DriftFilter* f : {&filter_, &confirmed_}) {
    if (f == &confirmed_ && !filter_.has_leg()) continue;
    if (!f->has_offset()) {
      if (!shadow_offset_) {
        f->start_offset(z, r);
        continue;
      }
      f->start_offset(wrap_pi(f->correction_rad() + shadow_offset_->first), shadow_offset_->second);
    }
    const double nu = f->offset_innovation(z);
    const double b = f->offset_rad();
    const bool refused = nu * nu > sq(p_.gate_sigmas) * f->offset_innovation_variance(r);
    if (!refused) f->observe_offset(z, r);
    if (f != &filter_) continue;
    ++(refused ? stats_.mag_refused : stats_.mag_used);
    if (measure_noise && !refused) {
      // The reading against the held heading alone, z - c (less a fixed reference), not the
      // innovation z - c - b: b is still being learnt from these same readings, and how it
      // moves while it converges is the filter's, not the structure's.
      if (mag_noise_.readings() == 0) mag_noise_reference_ = b;
      mag_noise_.add(wrap_pi(nu + b - mag_noise_reference_));
    }
  }
  if (filter_.has_offset()) shadow_offset_.reset();
}

// Inactive, the held heading is the host's (filter_ follows it), and a straight run is one the
// detector sees. Only readings the magnetometer flags disturbed count: a clean field outdoors
// is not the structure's, and would make a tunnel's readings look better than they are.
void HeadingDriftEliminator::observe_magnetometer_in_shadow(const FootfallInput& in) {
  if (!p_.use_magnetometer || !p_.mag_sigma_measured || !std::isfinite(in.mag_heading_rad)) return;
  ShadowMagNoise& sh = shadow_mag_noise_;
  if (in.mag_calibration != sh.calibration) {
    sh = ShadowMagNoise{};
    sh.calibration = in.mag_calibration;
  }
  // The offset wanders with every metre, read or not.
  if (sh.offset_variance >= 0.0)
    sh.offset_variance += sq(p_.mag_offset_walk_rad_sqrt_m) * std::hypot(in.step_east_m, in.step_north_m);
  if (!in.mag_disturbed) {
    sh.estimate.break_run();
    if (++sh.clean_in_row >= MagneticNoiseEstimate::kBatchSizes.front()) {
      sh = ShadowMagNoise{};
      sh.calibration = in.mag_calibration;
    }
    return;
  }
  sh.clean_in_row = 0;
  if (!detector_.straight()) {
    sh.estimate.break_run();
    return;
  }
  if (detector_.run().front().id != sh.run) {
    sh.estimate.break_run();
    sh.run = detector_.run().front().id;
  }
  const double r = wrap_pi(in.mag_heading_rad - in.pdr_heading_rad - filter_.correction_rad());
  if (sh.estimate.readings() == 0) sh.reference = r;
  const double z = wrap_pi(r - sh.reference);
  sh.estimate.add(z);
  // The offset's scalar Kalman filter, as DriftFilter's offset state would run it here.
  const double rv = mag_variance(sh.estimate);
  if (sh.offset_variance < 0.0) {
    sh.offset = z;
    sh.offset_variance = rv;
  } else {
    const double k = sh.offset_variance / (sh.offset_variance + rv);
    sh.offset += k * (z - sh.offset);
    sh.offset_variance *= 1.0 - k;
  }
}

double HeadingDriftEliminator::mag_variance(const MagneticNoiseEstimate& e) const {
  return p_.mag_sigma_measured && e.ready() ? std::max(kMinVariance, e.variance_rad2()) : sq(p_.mag_stride_sigma_rad);
}

void HeadingDriftEliminator::fill_values(const FootfallInput& in, HdeOutput& out) const {
  const bool leg = p_.mode == Mode::grid && detector_.straight() && leg_state_ != LegState::none;
  auto v = [&](const char* name, double value) { out.values.emplace_back(name, value); };
  v("state", static_cast<double>(static_cast<int>(out.state)));
  v("correction_deg", filter_.correction_rad() / kDeg);
  v("sigma_deg", std::sqrt(std::max(0.0, filter_.correction_variance_rad2())) / kDeg);
  v("drift_deg_h", filter_.drift_rad_s() / kDeg * 3600.0);
  v("drift_sigma_deg_h", std::sqrt(std::max(0.0, filter_.drift_variance())) / kDeg * 3600.0);
  if (p_.mode == Mode::grid) {
    v("building_deg", grid_.known() ? grid_.reference_rad() / kDeg : kNaN);
    v("dominant_deg", leg ? leg_direction_rad_ / kDeg : kNaN);
    v("leg_error_deg", leg ? leg_offset_rad_ / kDeg : kNaN);
  } else {
    v("stretch_deg", filter_.has_leg() ? wrap_two_pi(filter_.theta_rad()) / kDeg : kNaN);
    if (p_.use_magnetometer) {
      v("mag_offset_deg", filter_.has_offset() ? filter_.offset_rad() / kDeg : kNaN);
      v("mag_offset_sigma_deg", filter_.has_offset() ? std::sqrt(std::max(0.0, filter_.offset_variance())) / kDeg : kNaN);
      v("mag_sigma_deg", std::sqrt(mag_variance(mag_noise_)) / kDeg);
    }
  }
  v("leg_strides", static_cast<double>(detector_.run().size()));
  v("curvature_deg_m", detector_.curvature_rad_m() / kDeg);
  v("snaps", static_cast<double>(stats_.legs_snapped));
  v("refused", static_cast<double>(stats_.refusals));
  v("taken_back", static_cast<double>(stats_.legs_taken_back));
  v("walked_deg", wrap_two_pi(std::atan2(in.step_east_m, in.step_north_m) + filter_.correction_rad()) / kDeg);
}

std::string HeadingDriftEliminator::summary() const {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%llu footfalls, %llu %s snapped (%llu strides), %llu off grid, %llu refused, %llu suspensions, "
                "%llu curves taken back; drift %.1f deg/h",
                static_cast<unsigned long long>(stats_.footfalls), static_cast<unsigned long long>(stats_.legs_snapped),
                p_.mode == Mode::grid ? "legs" : "stretches", static_cast<unsigned long long>(stats_.strides_used),
                static_cast<unsigned long long>(stats_.legs_off_grid), static_cast<unsigned long long>(stats_.refusals),
                static_cast<unsigned long long>(stats_.suspensions),
                static_cast<unsigned long long>(stats_.legs_taken_back), filter_.drift_rad_s() / kDeg * 3600.0);
  std::string s = buf;
  if (p_.use_magnetometer) {
    std::snprintf(buf, sizeof buf, "; magnetic headings %llu measured, %llu refused",
                  static_cast<unsigned long long>(stats_.mag_used), static_cast<unsigned long long>(stats_.mag_refused));
    s += buf;
  }
  return s;
}

}  // namespace pdrnav::hde
