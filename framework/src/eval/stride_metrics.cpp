#include "pdrnav/eval/stride_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "pdrnav/io/csv_output_file.hpp"

namespace pdrnav::eval {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}
}  // namespace

StrideMetrics stride_metrics(const std::vector<StridePoint>& pts) {
  StrideMetrics m;
  std::vector<double> ratios;
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const StridePoint& a = pts[i - 1];
    const StridePoint& b = pts[i];
    if (!a.valid || !b.valid) continue;
    StrideRow r;
    r.t = b.t;
    r.distance_m = b.path_m;
    r.error_m = std::hypot(b.track_x - b.truth_x, b.track_y - b.truth_y);
    const double tx = b.track_x - a.track_x, ty = b.track_y - a.track_y;
    const double gx = b.truth_x - a.truth_x, gy = b.truth_y - a.truth_y;
    r.stride_m = std::hypot(tx, ty);
    r.truth_stride_m = std::hypot(gx, gy);
    r.heading_error_deg = kNaN;
    if (r.truth_stride_m >= kMinScoredStrideM) {
      ratios.push_back(r.stride_m / r.truth_stride_m);
      // Compass sense (docs/conventions.md): positive when the track's step points clockwise
      // of the truth's. atan2 of ENU vectors is counter-clockwise, hence truth - track.
      double e = std::remainder(std::atan2(gy, gx) - std::atan2(ty, tx), 2.0 * std::numbers::pi) * 180.0 / std::numbers::pi;
      if (e <= -180.0) e += 360.0;
      r.heading_error_deg = e;
      sum += e;
      sum2 += e * e;
      m.heading_max_deg = std::max(m.heading_max_deg, std::abs(e));
    }
    m.rows.push_back(r);
  }
  m.strides = m.rows.size();
  m.ratio_strides = ratios.size();
  m.stride_ratio_median = median(ratios);
  m.heading_mean_deg = ratios.empty() ? kNaN : sum / ratios.size();
  m.heading_rms_deg = ratios.empty() ? kNaN : std::sqrt(sum2 / ratios.size());
  if (ratios.empty()) m.heading_max_deg = kNaN;

  // Similarity fit truth ~ a * track + b (a complex: scale and rotation), over the valid points.
  std::complex<double> zt(0, 0), zg(0, 0);
  std::size_t n = 0;
  for (const auto& p : pts)
    if (p.valid) {
      zt += std::complex<double>(p.track_x, p.track_y);
      zg += std::complex<double>(p.truth_x, p.truth_y);
      ++n;
    }
  m.similarity_scale = kNaN;
  if (n >= 2) {
    zt /= static_cast<double>(n);
    zg /= static_cast<double>(n);
    std::complex<double> num(0, 0);
    double den = 0.0;
    for (const auto& p : pts)
      if (p.valid) {
        const std::complex<double> t = std::complex<double>(p.track_x, p.track_y) - zt;
        const std::complex<double> g = std::complex<double>(p.truth_x, p.truth_y) - zg;
        num += std::conj(t) * g;
        den += std::norm(t);
      }
    const double a = den > 0 ? std::abs(num) / den : 0.0;
    if (a > 0) m.similarity_scale = 1.0 / a;
  }
  return m;
}

void write_stride_csv(const std::string& path, const StrideMetrics& m) {
  CsvOutputFile out(path, "t,distance_m,error_m,stride_m,truth_stride_m,heading_error_deg", "per-stride table");
  for (const auto& r : m.rows) {
    if (std::isfinite(r.heading_error_deg)) {
      std::fprintf(out.stream(), "%.4f,%.3f,%.4f,%.4f,%.4f,%.3f\n", r.t, r.distance_m, r.error_m, r.stride_m,
                   r.truth_stride_m, r.heading_error_deg);
    } else {
      std::fprintf(out.stream(), "%.4f,%.3f,%.4f,%.4f,%.4f,\n", r.t, r.distance_m, r.error_m, r.stride_m,
                   r.truth_stride_m);
    }
    out.end_row();
  }
  out.close();
}

}  // namespace pdrnav::eval
