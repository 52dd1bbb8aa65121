#pragma once
// How much one disturbed magnetic heading is worth, measured on the walk itself. Straight-path
// mode reads a tunnel's disturbed heading as a relative measure (docs/hde.md); its error is
// the structure's field, a pattern correlated over tens of metres, not white noise, so what
// decides its weight is how well the pattern averages out over many footfalls. That depends
// on the structure (a near-periodic rail field averages out within a period, welds and
// joints need not), so it is measured where the heading is held by a stretch: the residuals
// m - psi - c - b of the readings there, in batches of consecutive footfalls. The variance of
// the batch means times the batch size is the variance per reading that a white-noise model
// must use to weigh a mean of many readings right (batch means, e.g. Flegal & Jones 2010);
// taken at several batch sizes, the largest, so a correlation longer than the small batches
// still counts once enough of the walk has shown it, and a pattern that cancels only over
// longer spans than the smallest batch is weighed as it is over short gaps. Never below the
// readings' own scatter: negative correlations are not trusted to cancel.
#include <array>
#include <cstddef>

namespace pdrnav::hde {

class MagneticNoiseEstimate {
 public:
  // Batch sizes, footfalls: 12-48 strides is 15-60 m, the rails' pattern and a bend's length.
  static constexpr std::array<std::size_t, 3> kBatchSizes{12, 24, 48};
  // A scale counts once it has this many complete batches; the estimate is ready once the
  // middle scale counts (96 readings, about 125 m of stretch).
  static constexpr std::size_t kMinBatches = 4;

  // One residual, rad, of a reading taken while a stretch holds the heading.
  void add(double residual_rad);
  // The stretch ended: the next residual does not continue the current batches.
  void break_run();
  // Everything forgotten (a new activation, a new magnetometer calibration).
  void reset() { *this = MagneticNoiseEstimate{}; }

  bool ready() const;
  // The variance per reading, rad^2 (meaningful once ready()).
  double variance_rad2() const;
  std::size_t readings() const { return n_; }

 private:
  struct Scale {
    double batch_sum = 0.0;  // the batch in progress
    std::size_t batch_n = 0;
    double means_sum = 0.0;  // complete batches: sum of means and of squared means
    double means_sum2 = 0.0;
    std::size_t batches = 0;
  };
  std::array<Scale, kBatchSizes.size()> scales_{};
  std::size_t n_ = 0;  // single residuals: count, sum, sum of squares
  double sum_ = 0.0;
  double sum2_ = 0.0;
};

}  // namespace pdrnav::hde
