#include "pdrnav/environment/environment_classifier.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace pdrnav::environment {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

double wrap_pi(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

std::string percent(double f) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f %%", 100.0 * f);
  return b;
}
}  // namespace

EnvironmentClassifier::EnvironmentClassifier(ClassifierParameters p) : p_(p) {}

std::optional<double> EnvironmentClassifier::fraction(Field which, std::size_t n) const {
  std::size_t seen = 0, hits = 0;
  for (auto it = field_.rbegin(); it != field_.rend() && seen < n; ++it) {
    if (*it == Field::none) continue;
    ++seen;
    hits += *it == which;
  }
  if (seen < n) return std::nullopt;
  return static_cast<double>(hits) / static_cast<double>(n);
}

EnvironmentClassifier::Spread EnvironmentClassifier::path_spread(double length_m) const {
  Spread s;
  if (path_.empty()) return s;
  s.full = distance_m_ - path_.front().distance_m >= length_m;
  double lo = path_.back().direction_rad, hi = lo;
  for (auto it = path_.rbegin(); it != path_.rend() && distance_m_ - it->distance_m <= length_m; ++it) {
    lo = std::min(lo, it->direction_rad);
    hi = std::max(hi, it->direction_rad);
  }
  s.rad = hi - lo;
  return s;
}

Proposal EnvironmentClassifier::update(const StrideEvidence& e) {
  // The field.
  Field f = Field::none;
  if (e.field_error_pct && e.dip_error_deg)
    f = std::abs(*e.field_error_pct) <= p_.clean_field_pct && std::abs(*e.dip_error_deg) <= p_.clean_dip_deg
            ? Field::clean
            : Field::disturbed;
  field_.push_back(f);
  const std::size_t keep = std::max(p_.clean_strides, p_.disturbed_strides) * 4;
  while (field_.size() > keep) field_.pop_front();
  without_reference_ = f == Field::none ? without_reference_ + 1 : 0;
  if (f != Field::none) clean_run_ = f == Field::clean ? clean_run_ + 1 : 0;

  // The path: walked direction of each real stride, unwrapped.
  rest_correction_rad_ += e.rest_heading_correction_rad;
  const double len = std::hypot(e.step_east_m, e.step_north_m);
  if (len >= p_.min_stride_m) {
    const double dir = std::atan2(e.step_east_m, e.step_north_m) - rest_correction_rad_;
    const double unwrapped = path_.empty() ? dir : path_.back().direction_rad + wrap_pi(dir - path_.back().direction_rad);
    distance_m_ += len;
    path_.push_back({distance_m_, unwrapped});
    const double horizon = std::max(p_.straight_path_m, p_.straight_path_indoor_m);
    while (path_.size() > 2 && distance_m_ - path_[1].distance_m >= horizon) path_.pop_front();
  }

  Proposal out;
  // Leaving an established context takes the long window (a clean patch inside a building
  // must not make it "outdoor"); out of "unknown" there is nothing to protect, and the short
  // window decides.
  const bool established = !e.current_context.empty() && e.current_context != "unknown";
  const auto clean = fraction(Field::clean, established ? p_.clean_strides : p_.disturbed_strides);
  const auto disturbed = fraction(Field::disturbed, p_.disturbed_strides);
  const double straight_m = e.current_context == "indoor" ? p_.straight_path_indoor_m : p_.straight_path_m;
  const Spread turn = path_spread(straight_m);
  const double max_turn = p_.max_path_turn_deg * kDeg;
  out.values = {{"clean_pct", clean ? 100.0 * *clean : std::nan("")},
                {"disturbed_pct", disturbed ? 100.0 * *disturbed : std::nan("")},
                {"path_turn_deg", turn.rad / kDeg},
                {"path_window_m", straight_m}};

  if (without_reference_ >= p_.unknown_strides) {
    out.context = "unknown";
    out.confidence = 1.0;
    out.reason = "no magnetic reference (no magnetometer, no site or not calibrated): cannot tell";
  } else if (clean && *clean >= p_.clean_fraction) {
    out.context = "outdoor";
    out.confidence = *clean;
    out.reason = "field and dip match the site's on " + percent(*clean) + " of the strides";
  } else if (established && e.current_context != "outdoor" && clean_run_ >= p_.exit_clean_run) {
    out.context = "outdoor";
    out.confidence = 1.0;
    out.reason = "field and dip match the site's on the last " + std::to_string(clean_run_) + " strides in a row";
  } else if (disturbed && *disturbed >= p_.disturbed_fraction) {
    if (turn.rad > max_turn) {
      out.context = "indoor";
      out.confidence = *disturbed;
      out.reason = "disturbed on " + percent(*disturbed) + " of the strides, with corners";
    } else if (turn.full && e.current_context == "indoor" && e.on_building_grid) {
      out.context = "indoor";
      out.confidence = *disturbed;
      out.reason = "disturbed on " + percent(*disturbed) + " of the strides, a straight corridor on the building's grid";
    } else if (turn.full) {
      out.context = "tunnel";
      out.confidence = *disturbed;
      out.reason = "disturbed on " + percent(*disturbed) + " of the strides, one straight path";
    } else {
      out.reason = "disturbed; not enough path yet to tell a building from a tunnel";
    }
  } else {
    out.reason = "mixed field: no change proposed";
  }
  return out;
}

}  // namespace pdrnav::environment
