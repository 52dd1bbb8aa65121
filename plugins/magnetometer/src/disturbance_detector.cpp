#include "pdrnav/magnetometer/disturbance_detector.hpp"

#include "pdrnav/magnetometer/magnetometer_calibration.hpp"
#include "pdrnav/sdk/angles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace pdrnav::magnetometer {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using angles::wrap_pi;

double median(std::vector<double> v) {
  const auto mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) {
    m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)));
  }
  return m;
}

}  // namespace

FieldGeometry field_geometry(const Eigen::Vector3d& m, double roll_rad, double pitch_rad) {
  const Eigen::Vector3d l = level(m, {roll_rad, pitch_rad});
  FieldGeometry g;
  g.magnitude_uT = m.norm();
  g.dip_rad = std::atan2(-l.z(), l.head<2>().norm());  // z is up: a downward field has l.z < 0
  return g;
}

DisturbanceDetector::DisturbanceDetector(const DisturbanceParams& params) : p_(params) {
  p_.startup_window_measurements = std::max<std::uint32_t>(1, p_.startup_window_measurements);
}

void DisturbanceDetector::set_reference(double field_magnitude_uT, double dip_rad) {
  reference_ = FieldReference{field_magnitude_uT, dip_rad, true};
  startup_.clear();
}

void DisturbanceDetector::reset() {
  const auto p = p_;
  *this = DisturbanceDetector(p);
}

void DisturbanceDetector::skip(double pdr_heading_increment_rad, double dt_s) {
  pdr_increment_since_prev_rad_ += pdr_heading_increment_rad;
  dt_since_prev_s_ += dt_s;
}

void DisturbanceDetector::feed_startup(double field_uT, double dip_rad) {
  startup_.emplace_back(field_uT, dip_rad);
  if (startup_.size() < p_.startup_window_measurements) return;
  std::vector<double> f, d;
  for (const auto& s : startup_) {
    f.push_back(s.x());
    d.push_back(s.y());
  }
  // Median, not the paper's plain average: one disturbed sample must not move the reference.
  const double f_ref = median(f), d_ref = median(d);
  const auto close = [&](const Eigen::Vector2d& s) {
    return std::abs(s.x() - f_ref) <= p_.startup_field_tolerance_fraction * f_ref &&
           std::abs(s.y() - d_ref) <= p_.startup_dip_tolerance_deg * kDeg;
  };
  const bool consistent = f_ref > 0.0 && std::all_of(startup_.begin(), startup_.end(), close);
  if (consistent) {
    reference_ = FieldReference{f_ref, d_ref, false};
    startup_.clear();
  } else {
    ++stats_.startup_windows_rejected;
    startup_.pop_front();  // slide on: the start-up site was not quiet (yet)
  }
}

DisturbanceResult DisturbanceDetector::update(const DisturbanceInput& in) {
  DisturbanceResult r;
  ++stats_.measurements;
  pdr_increment_since_prev_rad_ += in.pdr_heading_increment_rad;
  dt_since_prev_s_ += in.dt_s;

  const bool valid = std::isfinite(in.field_magnitude_uT) && std::isfinite(in.dip_rad) &&
                     std::isfinite(in.mag_heading_rad) &&
                     std::isfinite(in.pdr_heading_increment_rad) && std::isfinite(in.dt_s) &&
                     in.field_magnitude_uT > 0.0;
  r.field_error_fraction = r.dip_error_rad = r.turn_rate_error_rad_s = r.heading_error_rad = kNaN;
  if (!valid) {
    r.invalid_input = true;
    ++stats_.invalid_inputs;
    prev_mag_heading_rad_.reset();  // no rate across a broken sample
  } else {
    if (!reference_) feed_startup(in.field_magnitude_uT, in.dip_rad);
    if (reference_) {
      // Section 4.1, criterion 1 (and the dip, beyond the paper).
      r.field_error_fraction =
          (in.field_magnitude_uT - reference_->field_magnitude_uT) / reference_->field_magnitude_uT;
      r.dip_error_rad = in.dip_rad - reference_->dip_rad;
      r.field_strength = std::abs(r.field_error_fraction) > p_.field_strength_threshold_fraction;
      r.dip = std::abs(r.dip_error_rad) > p_.dip_threshold_deg * kDeg;
    } else {
      r.no_reference = p_.flag_until_reference;
    }
    // Section 4.1, criterion 2: both rates over the same interval, the magnetometer's from
    // consecutive headings (wrapped, so 359 -> 1 deg is +2 deg).
    if (prev_mag_heading_rad_ && dt_since_prev_s_ > 0.0 &&
        dt_since_prev_s_ <= p_.max_turn_rate_interval_s) {
      const double mag_increment = wrap_pi(in.mag_heading_rad - *prev_mag_heading_rad_);
      const double disagreement = wrap_pi(mag_increment - pdr_increment_since_prev_rad_);
      r.turn_rate_error_rad_s =
          disagreement / std::max(dt_since_prev_s_, p_.min_turn_rate_interval_s);
      r.turn_rate = std::abs(r.turn_rate_error_rad_s) > p_.turn_rate_threshold_deg_s * kDeg;
    }
    if (p_.heading_consistency && std::isfinite(in.predicted_heading_rad) && in.predicted_variance_rad2 >= 0.0) {
      r.heading_error_rad = wrap_pi(in.mag_heading_rad - in.predicted_heading_rad);
      const double limit =
          std::max(p_.heading_consistency_deg * kDeg, p_.consistency_sigmas * std::sqrt(in.predicted_variance_rad2));
      r.heading = std::abs(r.heading_error_rad) > limit;
    }
  }
  if (r.heading && !(r.field_strength || r.dip || r.turn_rate || r.invalid_input || r.no_reference)) {
    heading_only_run_.push_back(r.heading_error_rad);
    const auto [lo, hi] = std::minmax_element(heading_only_run_.begin(), heading_only_run_.end());
    if (*hi - *lo > p_.heading_consistency_deg * kDeg) heading_only_run_.erase(heading_only_run_.begin(), lo < hi ? lo + 1 : hi + 1);
    if (p_.relock_measurements > 0 && heading_only_run_.size() >= p_.relock_measurements) {
      r.heading = false;
      r.relock = true;
      heading_only_run_.clear();
      hold_remaining_ = 0;
    }
  } else {
    heading_only_run_.clear();
  }
  const bool fired = r.field_strength || r.dip || r.turn_rate || r.heading || r.invalid_input;
  // The next rate is taken from the last reading nothing fired on: a rate against a bent
  // heading would flag the first clean reading after a one-footfall anomaly as well.
  if (valid && !fired) {
    prev_mag_heading_rad_ = in.mag_heading_rad;
    pdr_increment_since_prev_rad_ = 0.0;
    dt_since_prev_s_ = 0.0;
  }
  if (fired) {
    hold_remaining_ = p_.hold_measurements;
  } else if (hold_remaining_ > 0) {
    r.held = true;
    --hold_remaining_;
  }
  r.disturbed = fired || r.held || r.no_reference;

  stats_.field_strength_triggers += r.field_strength;
  stats_.dip_triggers += r.dip;
  stats_.turn_rate_triggers += r.turn_rate;
  stats_.heading_triggers += r.heading;
  stats_.relocks += r.relock;
  stats_.held += r.held;
  stats_.no_reference += r.no_reference;
  stats_.flagged += r.disturbed;
  stats_.episodes += (r.disturbed && !last_disturbed_);
  last_disturbed_ = r.disturbed;
  return r;
}

}  // namespace pdrnav::magnetometer
