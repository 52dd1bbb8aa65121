#include "pdrnav/hde/straight_leg_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pdrnav/sdk/angles.hpp"

namespace pdrnav::hde {
namespace {
using angles::wrap_pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kSplitStanceS = 0.4;
}  // namespace

const char* to_string(LegBreak b) {
  switch (b) {
    case LegBreak::none: return "none";
    case LegBreak::short_stride: return "short stride";
    case LegBreak::standing: return "standing";
    case LegBreak::rest: return "rest";
    case LegBreak::turn: return "turn";
    case LegBreak::curve: return "curve";
  }
  return "?";
}

StraightLegDetector::StraightLegDetector(const StraightLegParams& p) : p_(p), curvature_(kNaN), curvature_se_(kNaN) {
  p_.window_strides = std::max<std::size_t>(p_.window_strides, 2);
}

LegBreak StraightLegDetector::add(double t, double direction, double length, double dt, bool rest, double drift,
                                  double drift_variance) {
  const bool had_run = !run_.empty();
  ended_.clear();
  if (had_run) ended_ = run_;
  auto broke = [&](LegBreak why) { return had_run ? why : LegBreak::none; };
  curvature_ = curvature_se_ = kNaN;
  // A rest rotated the PDR frame under this stride: it belongs to neither side.
  if (rest) {
    run_.clear();
    return broke(LegBreak::rest);
  }
  // No foot completes a stride in under 0.4 s, even running: a footfall that soon and that
  // close to the last is one stance the zero-velocity detector split in two. Not a stride,
  // and not a reason to end the leg (the next stride spans the whole swing).
  if (length < p_.min_stride_m && dt < kSplitStanceS && dt >= 0.0) {
    ended_.clear();
    return LegBreak::none;
  }
  if (!(length >= p_.min_stride_m) || !std::isfinite(direction)) {
    run_.clear();
    return broke(LegBreak::short_stride);
  }
  LegBreak why = LegBreak::none;
  if (!run_.empty() && dt > p_.max_stride_interval_s) {
    why = broke(LegBreak::standing);
    run_.clear();
  }
  LegStride s;
  s.id = next_id_++;
  s.t_s = t;
  s.length_m = length;
  if (run_.empty()) {
    s.direction_rad = direction;
    s.distance_m = length;
    run_.push_back(s);
    set_reference_drift(drift, drift_variance, t);
    return why;
  }
  s.direction_rad = run_.back().direction_rad + wrap_pi(direction - run_.back().direction_rad);
  s.distance_m = run_.back().distance_m + length;
  run_.push_back(s);
  if (!window_spread_ok()) {
    why = broke(LegBreak::turn);
    run_.erase(run_.begin(), run_.end() - 1);
    run_.back().distance_m = run_.back().length_m;
    set_reference_drift(drift, drift_variance, t);
    return why;
  }
  if (curved()) {
    why = broke(LegBreak::curve);
    run_.erase(run_.begin(), run_.end() - 1);
    run_.back().distance_m = run_.back().length_m;
    set_reference_drift(drift, drift_variance, t);
  }
  if (why == LegBreak::none) ended_.clear();
  return why;
}

void StraightLegDetector::update_reference_drift(double drift, double variance) {
  if (run_.empty() || !std::isfinite(drift) || !(variance >= 0.0)) return;
  set_reference_drift(drift, variance, run_.back().t_s);
}

void StraightLegDetector::set_reference_drift(double drift, double variance, double t) {
  run_drift_ = drift;
  run_drift_variance_ = variance;
  run_drift_t_ = t;
}

bool StraightLegDetector::window_spread_ok() const {
  const std::size_t n = std::min(run_.size(), p_.window_strides);
  double mean = 0.0;
  for (std::size_t i = run_.size() - n; i < run_.size(); ++i) mean += run_[i].direction_rad;
  mean /= static_cast<double>(n);
  for (std::size_t i = run_.size() - n; i < run_.size(); ++i)
    if (std::abs(run_[i].direction_rad - mean) > p_.spread_rad) return false;
  return true;
}

bool StraightLegDetector::curved() {
  // Strides within the trailing window; the oldest one counts if the window reaches into it.
  const double s_end = run_.back().distance_m;
  std::size_t first = run_.size() - 1;
  while (first > 0 && s_end - run_[first - 1].distance_m <= p_.curvature_window_m) --first;
  const std::size_t n = run_.size() - first;
  if (n < std::max<std::size_t>(p_.window_strides, 3)) return false;
  const double t0 = run_[first].t_s;
  double st = 0, sy = 0;
  for (std::size_t i = first; i < run_.size(); ++i) {
    st += run_[i].t_s - t0;
    sy += run_[i].direction_rad;
  }
  const double mt = st / static_cast<double>(n), my = sy / static_cast<double>(n);
  double stt = 0, sty = 0;
  for (std::size_t i = first; i < run_.size(); ++i) {
    const double dt = run_[i].t_s - t0 - mt;
    stt += dt * dt;
    sty += dt * (run_[i].direction_rad - my);
  }
  const double span_t = run_.back().t_s - t0;
  const double span_s = run_.back().distance_m - run_[first].distance_m;
  if (!(stt > 0.0) || !(span_t > 0.0) || !(span_s > 0.0)) return false;
  const double trend = sty / stt;  // rad/s; a straight path drifts at -d in the PDR frame
  // The nominal stride noise, or the scatter about the fitted line if that is larger (a
  // walker noisier than assumed must not read as a curve).
  double rss = 0.0;
  for (std::size_t i = first; i < run_.size(); ++i) {
    const double r = run_[i].direction_rad - my - trend * (run_[i].t_s - t0 - mt);
    rss += r * r;
  }
  const double sigma = std::max(p_.stride_sigma_rad, std::sqrt(rss / static_cast<double>(n - 2)));
  const double walk = p_.drift_walk_rad_s_sqrt_s * p_.drift_walk_rad_s_sqrt_s * std::max(0.0, run_.back().t_s - run_drift_t_);
  const double se = std::sqrt(sigma * sigma / stt + std::max(0.0, run_drift_variance_) + walk);
  const double excess = trend + run_drift_;
  const double speed = span_s / span_t;
  curvature_ = excess / speed;
  curvature_se_ = se / speed;
  return std::abs(excess) > p_.curvature_sigmas * se;
}

}  // namespace pdrnav::hde

namespace pdrnav::hde {

long bend_start(const std::deque<LegStride>& leg) {
  const long n = static_cast<long>(leg.size());
  long best = -1;
  double best_rss = std::numeric_limits<double>::infinity();
  // Hinge after stride h: y = a + k * max(0, s - s_h), a two-parameter least-squares fit.
  for (long h = -1; h < n - 2; ++h) {
    const double sh = h < 0 ? leg.front().distance_m - leg.front().length_m : leg[h].distance_m;
    double n1 = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const LegStride& st : leg) {
      const double x = std::max(0.0, st.distance_m - sh);
      n1 += 1;
      sx += x;
      sy += st.direction_rad;
      sxx += x * x;
      sxy += x * st.direction_rad;
    }
    const double det = n1 * sxx - sx * sx;
    if (!(det > 0.0)) continue;
    const double k = (n1 * sxy - sx * sy) / det;
    const double a = (sy - k * sx) / n1;
    double rss = 0;
    for (const LegStride& st : leg) {
      const double r = st.direction_rad - a - k * std::max(0.0, st.distance_m - sh);
      rss += r * r;
    }
    if (rss < best_rss) {
      best_rss = rss;
      best = h;
    }
  }
  return best;
}

}  // namespace pdrnav::hde
