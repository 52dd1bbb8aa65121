#include "pdrnav/hde/magnetic_noise_estimate.hpp"

#include <algorithm>

namespace pdrnav::hde {

void MagneticNoiseEstimate::add(double r) {
  ++n_;
  sum_ += r;
  sum2_ += r * r;
  for (std::size_t i = 0; i < scales_.size(); ++i) {
    Scale& s = scales_[i];
    s.batch_sum += r;
    if (++s.batch_n < kBatchSizes[i]) continue;
    const double m = s.batch_sum / static_cast<double>(s.batch_n);
    s.means_sum += m;
    s.means_sum2 += m * m;
    ++s.batches;
    s.batch_sum = 0.0;
    s.batch_n = 0;
  }
}

void MagneticNoiseEstimate::break_run() {
  for (Scale& s : scales_) {
    s.batch_sum = 0.0;
    s.batch_n = 0;
  }
}

bool MagneticNoiseEstimate::ready() const { return scales_[1].batches >= kMinBatches; }

double MagneticNoiseEstimate::variance_rad2() const {
  if (n_ < 2) return 0.0;
  const double n = static_cast<double>(n_);
  double v = std::max(0.0, (sum2_ - sum_ * sum_ / n) / (n - 1.0));  // the readings' own scatter
  for (std::size_t i = 0; i < scales_.size(); ++i) {
    const Scale& s = scales_[i];
    if (s.batches < kMinBatches) continue;
    const double k = static_cast<double>(s.batches);
    const double var_means = std::max(0.0, (s.means_sum2 - s.means_sum * s.means_sum / k) / (k - 1.0));
    v = std::max(v, static_cast<double>(kBatchSizes[i]) * var_means);
  }
  return v;
}

}  // namespace pdrnav::hde
