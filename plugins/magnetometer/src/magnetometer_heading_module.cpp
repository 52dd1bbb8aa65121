#include "pdrnav/magnetometer/magnetometer_heading_module.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <numbers>

#include "pdrnav/sdk/angles.hpp"

namespace pdrnav::magnetometer {

namespace {

constexpr double kDeg = angles::kDegToRad;
using angles::wrap_two_pi;

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

}  // namespace

MagnetometerHeadingModule::MagnetometerHeadingModule(const ModuleParams& params, std::optional<ReferenceField> reference,
                                                     Log log)
    : p_(params),
      reference_(reference),
      log_(std::move(log)),
      turns_(params.turn),
      detector_(params.disturbance),
      filter_(params.filter),
      levelling_(params.levelling) {
  if (p_.declination_rad) {
    declination_rad_ = *p_.declination_rad;
  } else if (reference_) {
    declination_rad_ = reference_->declination_rad;
  } else if (log_) {
    log_(true, "no site and no declination_deg: headings are magnetic, not true");
  }
  if (reference_) {
    detector_.set_reference(reference_->total_uT, reference_->inclination_rad);
    if (!p_.gates.reference_horizontal_uT) p_.gates.reference_horizontal_uT = reference_->horizontal_uT;
    // IGRF's vertical component, body-up: a levelled z of -Z (Z positive down).
    p_.calibrator.reference_vertical_uT = -reference_->total_uT * std::sin(reference_->inclination_rad);
  }
  if (p_.calibration_file.empty()) return;
  const LoadResult loaded = load_calibration(p_.calibration_file);
  if (!loaded.ok()) {
    if (log_)
      log_(true, loaded.message + (p_.background_calibration ? "; uncalibrated until the first full turn"
                                                             : "; uncalibrated (background calibration is off)"));
    return;
  }
  use_calibration(loaded.value->calibration, loaded.value->origin.levelled_input);
  if (log_) log_(false, p_.calibration_file + ": calibration loaded");
}

void MagnetometerHeadingModule::use_calibration(const MagnetometerCalibration& c, bool levelled_input) {
  calibration_ = c;
  calibration_levelled_ = levelled_input;
  // A new calibration changes the corrected field: the start-up reference (if any) and the
  // turn-rate history belong to the old one.
  detector_.reset();
  if (reference_) detector_.set_reference(reference_->total_uT, reference_->inclination_rad);
}

void MagnetometerHeadingModule::seed(double heading_rad, double variance_rad2) {
  pending_seed_ = std::make_pair(heading_rad, variance_rad2);
}

void MagnetometerHeadingModule::fit_reference(MagnetometerCalibration& c) const {
  // Eq. 15 maps the ellipse onto a circle of the ellipse's own mean radius; the sensor's
  // common scale error stays in it. IGRF's H removes it, so |B| and dip compare with IGRF.
  if (!reference_ || !p_.scale_to_reference || !(c.field_radius_uT > 0.0)) return;
  c.soft_iron_correction *= reference_->horizontal_uT / c.field_radius_uT;
  c.field_radius_uT = reference_->horizontal_uT;
}

void MagnetometerHeadingModule::try_background_calibration(double t) {
  const auto& turn = turns_.turn();
  ++stats_.calibration_attempts;
  std::vector<Eigen::Vector3d> m;
  m.reserve(turn.size());
  for (const auto& p : turn) m.push_back(p.reading.field_uT);
  GateVerdict verdict;
  CalibrationResult r;
  try {
    r = MagnetometerCalibrator(p_.calibrator).calibrate(m);
    verdict = check_calibration(r.calibration, p_.gates);
  } catch (const std::exception& e) {
    verdict.failures.push_back({Gate::kConvergence, e.what()});
  }
  r.calibration.stats.footfalls = turns_.turn_footfalls();
  const std::string when =
      format("full turn of %.0f footfalls (%.0f readings), ", static_cast<double>(turns_.turn_footfalls()),
             static_cast<double>(turn.size())) +
      format("t %.1f to %.1f s", turn.front().t, t);
  const double t_start = turn.front().t;
  if (!verdict.accepted()) {
    turns_.consume(false);  // invalidates turn
    stats_.last_rejection = verdict.summary();
    if (log_) log_(false, "calibration at " + when + " rejected: " + stats_.last_rejection);
    return;
  }
  fit_reference(r.calibration);
  // A saved or earlier calibration is replaced only by a better one (its own heading-error
  // estimate), or when this turn shows it wrong: it explains the turn's readings far worse
  // than the new fit does (the boot's iron changed).
  std::string why = "no calibration yet";
  if (calibration_) {
    const double fresh = r.calibration.stats.ellipse_sigma_uT;
    const double old_fit = calibration_levelled_ ? 0.0 : calibration_->radial_sigma_uT(m);
    const bool wrong = !calibration_levelled_ && old_fit > std::max(3.0 * fresh, fresh + 1.0);
    const double q_new = r.calibration.heading_sigma_rad(), q_old = calibration_->heading_sigma_rad();
    if (wrong) {
      why = format("the current one is off on this turn (%.2f uT against the new fit's %.2f uT)", old_fit, fresh);
    } else if (q_new < q_old) {
      why = format("better than the current one (heading sigma %.2f against %.2f deg)", q_new / kDeg, q_old / kDeg);
    } else {
      if (log_)
        log_(false, "calibration at " + when +
                        format(" kept the current one: the new fit is no better (heading sigma %.2f against %.2f deg)",
                               q_new / kDeg, q_old / kDeg));
      fit_levelling_offset(turn);
      turns_.consume(true);
      return;
    }
  }
  use_calibration(r.calibration, false);
  ++stats_.calibrations_accepted;
  calibrated_now_ = true;
  if (log_)
    log_(false, "calibration at " + when +
                    format(" accepted: hard iron %.2f, %.2f uT, axis ratio %.3f", r.calibration.hard_iron_uT.x(),
                           r.calibration.hard_iron_uT.y(), r.calibration.stats.axis_ratio) +
                    " (" + why + ")");
  fit_levelling_offset(turn);
  turns_.consume(true);
  if (p_.calibration_file.empty()) return;
  StoredCalibration stored{r.calibration, {}};
  stored.origin.data_t_start_s = t_start;
  stored.origin.data_t_end_s = t;
  stored.origin.source = "background calibration";
  stored.origin.levelled_input = false;
  if (reference_) stored.origin.site = CalibrationSite{reference_->latitude_deg, reference_->longitude_deg, reference_->altitude_m};
  try {
    save_calibration(p_.calibration_file, stored);
  } catch (const std::exception& e) {
    // Navigation goes on with the new calibration; only the next walk's start is affected.
    if (log_) log_(true, std::string("cannot save the calibration: ") + e.what());
  }
}

void MagnetometerHeadingModule::fit_levelling_offset(const std::vector<TurnPoint>& turn) {
  if (!p_.levelling.enabled) return;
  std::vector<LevelledReading> levelled;
  levelled.reserve(turn.size());
  for (const auto& p : turn)
    levelled.push_back({corrected_levelled(p.reading.field_uT, p.reading.tilt), p.reading.tilt, p.reading.accel_bias_mps2});
  const std::string refused = levelling_.fit(levelled);
  if (!log_) return;
  if (refused.empty()) {
    const Eigen::Vector2d e = levelling_.accel_error_mps2();
    log_(false, format("levelling offset at this turn: the attitude's accel error is %.4f, %.4f m/s^2 (heading frame)",
                       e.x(), e.y()));
  } else {
    log_(false, "levelling offset not taken at this turn: " + refused);
  }
}

Eigen::Vector3d MagnetometerHeadingModule::corrected_levelled(const Eigen::Vector3d& m_body, const Tilt& tilt) const {
  if (!calibration_) return level(m_body, tilt);
  return calibration_levelled_ ? calibration_->apply(level(m_body, tilt)) : level(calibration_->apply(m_body), tilt);
}

namespace {
constexpr std::size_t kReadingsPerFootfall = 8;

// ZYX Euler angles of a body -> ENU attitude: R = Rz(yaw) Ry(pitch) Rx(roll).
struct Euler {
  double yaw, pitch, roll;
};
Euler euler_of(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  return {std::atan2(r(1, 0), r(0, 0)), std::asin(std::clamp(-r(2, 0), -1.0, 1.0)), std::atan2(r(2, 1), r(2, 2))};
}
}  // namespace

std::vector<TurnReading> MagnetometerHeadingModule::calibration_readings(
    const ModuleInput& in, const std::optional<Eigen::Vector3d>& stance_mean) const {
  if (!stance_mean) return {};
  if (in.stance_readings.empty()) return {{*stance_mean, in.tilt, in.accel_bias_mps2}};
  // The stance's own readings, at most kReadingsPerFootfall of them spread evenly over it:
  // the points of the circle at full rate. All of the stance, not only its flattest part:
  // picking by tilt biases the subset towards one end of the foot's roll.
  std::vector<TurnReading> out;
  const std::size_t n = in.stance_readings.size(), k = std::min(n, kReadingsPerFootfall);
  for (std::size_t i = 0; i < k; ++i) {
    const auto& r = in.stance_readings[i * n / k];
    const Euler e = euler_of(r.attitude);
    if (r.mag_body_uT.allFinite()) out.push_back({r.mag_body_uT, Tilt{e.roll, e.pitch}, in.accel_bias_mps2});
  }
  if (out.empty()) return {{*stance_mean, in.tilt, in.accel_bias_mps2}};
  return out;
}

Eigen::Vector3d MagnetometerHeadingModule::levelled_field(const ModuleInput& in) const {
  Eigen::Vector3d c = levelled_stance(in);
  const Euler e = euler_of(in.footfall_attitude);
  const Tilt tilt = in.stance_readings.empty() ? in.tilt : Tilt{e.roll, e.pitch};
  c.head<2>() -= levelling_.offset_uT(c, tilt, in.accel_bias_mps2);
  return c;
}

Eigen::Vector3d MagnetometerHeadingModule::levelled_stance(const ModuleInput& in) const {
  if (in.stance_readings.empty()) return corrected_levelled(in.mag_body_uT, in.tilt);
  // Each reading levelled with its own attitude, turned into the footfall's heading frame by
  // the PDR's yaw change since, then averaged. With R = Rz(yaw) Ry(pitch) Rx(roll), levelling
  // is Rz(-yaw) R, so the turn into the footfall's frame makes it Rz(-yaw_ff) R_i: one
  // quaternion rotation per reading (this runs at every stance sample).
  const double yaw_ff = euler_of(in.footfall_attitude).yaw;
  const double n = static_cast<double>(in.stance_readings.size());
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  if (calibration_ && calibration_levelled_) {
    // An older calibration fitted to levelled vectors is applied after levelling.
    for (const auto& r : in.stance_readings) {
      const Euler e = euler_of(r.attitude);
      const Eigen::Vector3d c = corrected_levelled(r.mag_body_uT, Tilt{e.roll, e.pitch});
      const double d = e.yaw - yaw_ff;  // counter-clockwise
      const double cd = std::cos(d), sd = std::sin(d);
      sum += Eigen::Vector3d(cd * c.x() - sd * c.y(), sd * c.x() + cd * c.y(), c.z());
    }
    return sum / n;
  }
  for (const auto& r : in.stance_readings)
    sum += r.attitude * (calibration_ ? calibration_->apply(r.mag_body_uT) : r.mag_body_uT);
  return Eigen::AngleAxisd(-yaw_ff, Eigen::Vector3d::UnitZ()) * (sum / n);
}

ModuleOutput MagnetometerHeadingModule::on_footfall(const ModuleInput& in) {
  ++stats_.footfalls;
  calibrated_now_ = false;
  // The host's seed is the fused heading at this footfall, this stride's turn included
  // (HeadingFusion seeds just before it passes the footfall): it is not predicted again.
  bool seeded_here = false;
  if (pending_seed_) {
    // A relative host heading (nothing absolute has set it yet) is no prior for an absolute
    // sensor: the first good magnetometer heading seeds the filter instead.
    if (in.fused_absolute) {
      filter_.seed(pending_seed_->first, pending_seed_->second);
      seeded_here = true;
    } else {
      filter_.reset();
    }
    pending_seed_.reset();
  }
  if (std::isnan(last_rest_t_)) last_rest_t_ = in.t;
  double increment = in.pdr_heading_increment_rad;
  if (in.rest_heading_correction_rad != 0.0) {
    // The PDR filter just removed the drift it had gathered since its last rest: a mean drift
    // rate of -correction / span (its own model: a steady bias error over the interval). This
    // filter has run on the gyros alone only since its last reading, subtracting its bias
    // estimate meanwhile; its error is (rate - bias) * own, and that is what comes out.
    const double span = in.t - last_rest_t_;
    const double own = std::clamp(std::isnan(last_update_t_) ? span : in.t - std::max(last_update_t_, last_rest_t_), 0.0,
                                  std::max(span, 0.0));
    if (span > 0.0 && filter_.seeded())
      increment += own / span * in.rest_heading_correction_rad + filter_.bias_rad_s() * own;
    last_rest_t_ = in.t;
  }
  if (filter_.seeded() && !seeded_here) filter_.predict(increment, in.dt_s);

  const bool finite = in.has_mag && in.mag_body_uT.allFinite() && std::isfinite(in.tilt.roll_rad) &&
                      std::isfinite(in.tilt.pitch_rad);
  std::optional<Eigen::Vector3d> body;
  if (finite) body = in.mag_body_uT;
  // The turn's body vectors are fitted as they are (the paper's "rotating the magnetometer
  // horizontally": a stance foot on flat ground is level within a degree or two), and the
  // correction is applied in the body frame before levelling, where hard and soft iron live:
  // on a 14 deg slope a levelled-frame correction misplaces the hard iron by ~0.2 uT (0.5 deg).
  if (p_.background_calibration && turns_.add(in.t, in.pdr_heading_increment_rad, calibration_readings(in, body)))
    try_background_calibration(in.t);

  ModuleOutput out;
  out.calibrating = !calibration_;
  out.calibrated_now = calibrated_now_;
  double mag_heading = std::numeric_limits<double>::quiet_NaN();
  DisturbanceResult d;
  // Uncalibrated, the readings are taken as they come (the sensor's own factory calibration):
  // still good enough to watch for disturbances, not (by default) to steer the heading.
  const bool steer = calibration_ || p_.aid_uncalibrated;
  if (body) {
    const Eigen::Vector3d c = levelled_field(in);
    mag_heading = wrap_two_pi(level_heading_rad(c.head<2>()) + declination_rad_);
    DisturbanceInput di;
    di.field_magnitude_uT = c.norm();
    di.dip_rad = std::atan2(-c.z(), c.head<2>().norm());
    di.mag_heading_rad = mag_heading;
    di.pdr_heading_increment_rad = in.pdr_heading_increment_rad;
    di.dt_s = in.dt_s;
    if (filter_.seeded()) {
      di.predicted_heading_rad = filter_.heading_rad();
      di.predicted_variance_rad2 = filter_.heading_variance_rad2();
    }
    d = detector_.update(di);
    ++stats_.measurements;
    out.disturbed = d.disturbed;
    stats_.flagged += d.disturbed;
    if (d.relock && steer) {
      // Steadily off the gyro-propagated heading while strength, dip and rate are right: the
      // prediction drifted (a long disturbance), not the field. Start over from the sensor.
      const double r = p_.filter.mag_heading_sigma_deg * kDeg;
      filter_.seed(mag_heading, r * r);
      ++stats_.updates;
      last_update_t_ = in.t;
    } else if (!d.disturbed && steer) {
      const UpdateOutcome u = filter_.update(mag_heading);
      out.rejected = u == UpdateOutcome::rejected;
      if (!out.rejected && u != UpdateOutcome::invalid) last_update_t_ = in.t;
      stats_.updates += u == UpdateOutcome::applied || u == UpdateOutcome::forced || u == UpdateOutcome::seeded;
    }
    out.values = {{"mag_heading_deg", mag_heading / kDeg},
                  {"field_uT", di.field_magnitude_uT},
                  {"dip_deg", di.dip_rad / kDeg},
                  {"field_error_pct", 100.0 * d.field_error_fraction},
                  {"dip_error_deg", d.dip_error_rad / kDeg},
                  {"turn_rate_error_deg_s", d.turn_rate_error_rad_s / kDeg},
                  {"heading_error_deg", d.heading_error_rad / kDeg},
                  {"criteria", static_cast<double>(d.field_strength * 1 + d.dip * 2 + d.turn_rate * 4 + d.heading * 8 +
                                                   d.held * 16 + d.no_reference * 32 + d.relock * 64)}};
  } else {
    detector_.skip(in.pdr_heading_increment_rad, in.dt_s);
  }
  out.values.emplace_back("disturbed", out.disturbed ? 1.0 : 0.0);
  out.values.emplace_back("innovation_deg", filter_.last_innovation_rad() / kDeg);
  out.values.emplace_back("bias_deg_h", filter_.bias_rad_s() / kDeg * 3600.0);
  out.values.emplace_back("calibrations", static_cast<double>(stats_.calibrations_accepted));
  out.values.emplace_back("levelling_error_x_mps2", levelling_.accel_error_mps2().x());
  out.values.emplace_back("levelling_error_y_mps2", levelling_.accel_error_mps2().y());
  out.values.emplace_back("flagged_pct", stats_.measurements ? 100.0 * static_cast<double>(stats_.flagged) /
                                                                   static_cast<double>(stats_.measurements)
                                                             : 0.0);

  if (filter_.seeded()) {
    out.has_heading = true;
    out.heading_rad = filter_.heading_rad();
    out.variance_rad2 = filter_.heading_variance_rad2();
  }
  if (!calibration_) {
    out.status = stats_.calibration_attempts ? "uncalibrated: " + stats_.last_rejection
                                             : "uncalibrated: walk a full circle in a clear spot";
  } else if (out.disturbed) {
    out.status = format("disturbed (field %+.1f %%, dip %+.1f deg): gyro only", 100.0 * d.field_error_fraction,
                        d.dip_error_rad / kDeg);
  } else if (std::isfinite(mag_heading)) {
    out.status = format("magnetic heading %.1f deg, filter sigma %.2f deg", mag_heading / kDeg,
                        std::sqrt(filter_.heading_variance_rad2()) / kDeg);
  } else {
    out.status = "no magnetometer reading";
  }
  return out;
}

std::string MagnetometerHeadingModule::summary() const {
  const auto& s = stats_;
  const auto& d = detector_.statistics();
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "%llu readings, %llu flagged (%.1f %%: field %llu, dip %llu, rate %llu, heading %llu, held %llu, no "
                "reference %llu), %llu filter updates, %llu relocks; calibrations %llu of %llu attempts accepted",
                static_cast<unsigned long long>(s.measurements), static_cast<unsigned long long>(s.flagged),
                s.measurements ? 100.0 * static_cast<double>(s.flagged) / static_cast<double>(s.measurements) : 0.0,
                static_cast<unsigned long long>(d.field_strength_triggers), static_cast<unsigned long long>(d.dip_triggers),
                static_cast<unsigned long long>(d.turn_rate_triggers), static_cast<unsigned long long>(d.heading_triggers),
                static_cast<unsigned long long>(d.held), static_cast<unsigned long long>(d.no_reference),
                static_cast<unsigned long long>(s.updates), static_cast<unsigned long long>(d.relocks),
                static_cast<unsigned long long>(s.calibrations_accepted),
                static_cast<unsigned long long>(s.calibration_attempts));
  return buf;
}

}  // namespace pdrnav::magnetometer
