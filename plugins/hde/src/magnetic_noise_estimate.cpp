#include "pdrnav/hde/magnetic_noise_estimate.hpp"

#include <algorithm>

namespace pdrnav::hde {

void MagneticNoiseEstimate::add(double r) {
  ++n_;
  sum_ += r;
  sum2_ += r * r;
  for (std::size_t i = 0; i < scales_.size(); ++i) {
    Scale& s = scales_[i];
    const std::size_t b = kBatchSizes[i];
    s.window_sum += r;
    if (run_n_ >= b) s.window_sum -= recent_[(run_n_ - b) % kLargestBatch];  // it leaves the window
    if (run_n_ + 1 < b) continue;
    const double m = s.window_sum / static_cast<double>(b);
    s.means_sum += m;
    s.means_sum2 += m * m;
    ++s.windows;
  }
  recent_[run_n_ % kLargestBatch] = r;
  ++run_n_;
}

void MagneticNoiseEstimate::break_run() {
  run_n_ = 0;
  for (Scale& s : scales_) s.window_sum = 0.0;
}

bool MagneticNoiseEstimate::counts(const Scale& s, std::size_t batch) {
  return s.windows >= (kMinBatches - 1) * batch + 1;
}

bool MagneticNoiseEstimate::ready() const { return counts(scales_[1], kBatchSizes[1]); }

double MagneticNoiseEstimate::variance_rad2() const {
  if (n_ < 2) return 0.0;
  const double n = static_cast<double>(n_);
  double v = std::max(0.0, (sum2_ - sum_ * sum_ / n) / (n - 1.0));  // the readings' own scatter
  for (std::size_t i = 0; i < scales_.size(); ++i) {
    const Scale& s = scales_[i];
    if (!counts(s, kBatchSizes[i])) continue;
    const double k = static_cast<double>(s.windows);
    const double var_means = std::max(0.0, (s.means_sum2 - s.means_sum * s.means_sum / k) / (k - 1.0));
    v = std::max(v, static_cast<double>(kBatchSizes[i]) * var_means);
  }
  return v;
}

}  // namespace pdrnav::hde
