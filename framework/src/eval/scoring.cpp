#include "pdrnav/eval/scoring.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace pdrnav::eval {

namespace {

struct Xy {
  double x = 0.0;
  double y = 0.0;
};

double norm(Xy v) { return std::hypot(v.x, v.y); }

// Track position at time t: the nearest footfall if within tolerance, else interpolated.
struct Sample {
  Xy pos;
  long long footfall = -1;
};

Sample sample_track(const std::vector<TrackRow>& track, double t, double tolerance) {
  const auto later = std::lower_bound(track.begin(), track.end(), t,
                                      [](const TrackRow& p, double time) { return p.t < time; });
  auto nearest = later;
  if (later == track.end() ||
      (later != track.begin() && t - std::prev(later)->t <= later->t - t)) {
    nearest = std::prev(later);
  }
  if (std::fabs(nearest->t - t) <= tolerance) {
    return {{nearest->x, nearest->y}, nearest - track.begin()};
  }
  if (later == track.begin()) return {{later->x, later->y}, -1};
  if (later == track.end()) return {{track.back().x, track.back().y}, -1};
  const auto& a = *std::prev(later);
  const auto& b = *later;
  const double f = (t - a.t) / (b.t - a.t);
  return {{a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)}, -1};
}

Xy rotate(Xy v, double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}

double wrap_deg(double deg) {
  deg = std::remainder(deg, 360.0);  // [-180, 180]
  return deg == -180.0 ? 180.0 : deg;
}

double pct(double part, double whole) {
  return whole > 0.0 ? 100.0 * part / whole : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

GcpScore score_gcp(const std::vector<TrackRow>& track, const std::vector<GcpStride>& truth,
                   const GcpOptions& options) {
  if (track.empty()) throw std::invalid_argument("track has no footfalls to score");
  if (truth.size() < 2) throw std::invalid_argument("ground truth needs at least two strides");
  for (std::size_t i = 1; i < track.size(); ++i) {
    if (!(track[i].t > track[i - 1].t)) throw std::invalid_argument("track times do not increase");
  }
  for (std::size_t i = 1; i < truth.size(); ++i) {
    if (!(truth[i].t > truth[i - 1].t)) {
      throw std::invalid_argument("ground-truth stride times do not increase");
    }
  }

  GcpScore score;
  score.strides = truth.size();
  score.footfalls = track.size();
  score.distance_m = gcp_path_length(truth);

  // Both sides relative to stride 0, so the alignment is a pure rotation (+ mirror).
  std::vector<Sample> samples;
  samples.reserve(truth.size());
  for (const auto& s : truth) {
    samples.push_back(sample_track(track, s.t, options.match_tolerance_s));
  }
  const Xy track0 = samples.front().pos;
  std::vector<Xy> p(truth.size());
  std::vector<Xy> g(truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) {
    p[i] = {samples[i].pos.x - track0.x, samples[i].pos.y - track0.y};
    g[i] = {truth[i].x - truth.front().x, truth[i].y - truth.front().y};
  }

  std::size_t anchor = 0;
  for (std::size_t i = 1; i < g.size(); ++i) {
    if (norm(g[i]) >= options.anchor_min_distance_m) {
      anchor = i;
      break;
    }
    if (norm(g[i]) > norm(g[anchor])) anchor = i;  // fallback: the farthest
  }
  if (!(norm(g[anchor]) > 1e-9)) {
    throw std::invalid_argument("ground-control points never leave the start");
  }
  score.anchor_stride = truth[anchor].stride;

  struct Fit {
    double angle = 0.0;
    double mean = std::numeric_limits<double>::infinity();
    std::vector<double> err;
  };
  auto fit = [&](bool mirror) {
    const double flip = mirror ? -1.0 : 1.0;
    const Xy ga{g[anchor].x, flip * g[anchor].y};
    Fit f;
    // A track that has not moved at the anchor has no direction: leave it unrotated and let
    // the errors say how bad it is.
    if (norm(p[anchor]) > 1e-9) {
      f.angle = std::atan2(p[anchor].y, p[anchor].x) - std::atan2(ga.y, ga.x);
    }
    double sum = 0.0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      const Xy t = rotate({g[i].x, flip * g[i].y}, f.angle);
      f.err.push_back(std::hypot(p[i].x - t.x, p[i].y - t.y));
      sum += f.err.back();
    }
    f.mean = sum / static_cast<double>(g.size());
    return f;
  };
  const Fit direct = fit(false);
  const Fit mirrored = fit(true);
  // Margin: a straight walk fits both ways equally, and rounding must not call it mirrored.
  score.mirrored = mirrored.mean < direct.mean - 1e-9;
  const Fit& best = score.mirrored ? mirrored : direct;
  score.rotation_deg = wrap_deg(best.angle * 180.0 / std::numbers::pi);

  const double flip = score.mirrored ? -1.0 : 1.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    StrideResult r;
    r.stride = truth[i].stride;
    r.t = truth[i].t;
    r.footfall = samples[i].footfall;
    r.missed = r.footfall < 0;
    r.track_x = p[i].x;
    r.track_y = p[i].y;
    const Xy t = rotate({g[i].x, flip * g[i].y}, best.angle);
    r.truth_x = t.x;
    r.truth_y = t.y;
    r.error_m = best.err[i];
    if (r.missed) {
      ++score.missed;
      score.missed_strides.push_back(r.stride);
    }
    score.max_m = std::max(score.max_m, r.error_m);
    score.per_stride.push_back(r);
  }
  score.mean_m = best.mean;
  score.final_m = best.err.back();
  std::vector<StridePoint> pts;
  double path = 0.0;
  for (std::size_t i = 0; i < score.per_stride.size(); ++i) {
    const StrideResult& r = score.per_stride[i];
    if (i > 0) path += std::hypot(truth[i].x - truth[i - 1].x, truth[i].y - truth[i - 1].y);
    pts.push_back({r.t, r.track_x, r.track_y, r.truth_x, r.truth_y, path, !r.missed});
  }
  score.stride_stats = stride_metrics(pts);
  score.mean_pct = pct(score.mean_m, score.distance_m);
  score.max_pct = pct(score.max_m, score.distance_m);
  score.final_pct = pct(score.final_m, score.distance_m);
  return score;
}

LoopScore score_loop(const std::vector<TrackRow>& track) {
  LoopScore score;
  score.footfalls = track.size();
  Xy prev{0.0, 0.0};
  for (const auto& p : track) {
    score.distance_m += std::hypot(p.x - prev.x, p.y - prev.y);
    prev = {p.x, p.y};
  }
  score.end_to_start_m = norm(prev);
  score.end_to_start_pct = pct(score.end_to_start_m, score.distance_m);
  return score;
}

}  // namespace pdrnav::eval
