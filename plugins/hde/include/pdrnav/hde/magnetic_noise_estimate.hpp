#pragma once
// How much one disturbed magnetic heading is worth, measured on the walk itself. Straight-path
// mode reads a tunnel's disturbed heading as a relative measure (docs/hde.md); its error is
// the structure's field, a pattern correlated over tens of metres, not white noise, so what
// decides its weight is how well the pattern averages out over many footfalls. That depends
// on the structure (a near-periodic rail field averages out within a period, welds and
// joints need not), so it is measured where the heading is held by a stretch: the residuals
// m - psi - c of the readings there, over batches of consecutive footfalls. The variance of
// the batch means times the batch size is the variance per reading that a white-noise model
// must use to weigh a mean of many readings right (batch means, e.g. Flegal & Jones 2010).
// The batches overlap (every window of B consecutive readings, Meketon & Schmeiser 1984): a
// pattern with a period near twice the batch (the simulated rails' 35 m, 24 strides, against
// 12) gives disjoint batch means that alternate by up to +-5 deg, or hardly at all, depending
// on where the first batch began; the same tunnel read 6 or 17 deg a reading by that phase.
// Taken at several batch sizes, the largest, so a correlation longer than the small batches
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
  static constexpr std::size_t kLargestBatch = kBatchSizes.back();
  // A scale counts once its windows span this many batches (in one run: (k - 1) B + 1
  // windows); the estimate is ready once the middle scale counts (96 readings, about 125 m of
  // stretch).
  static constexpr std::size_t kMinBatches = 4;

  // One residual, rad, of a reading taken while a stretch holds the heading.
  void add(double residual_rad);
  // The stretch ended: the next residual does not continue the current windows.
  void break_run();
  // Everything forgotten (a new activation, a new magnetometer calibration).
  void reset() { *this = MagneticNoiseEstimate{}; }

  bool ready() const;
  // The variance per reading, rad^2 (meaningful once ready()).
  double variance_rad2() const;
  std::size_t readings() const { return n_; }

 private:
  struct Scale {
    double window_sum = 0.0;  // the run's last B readings
    double means_sum = 0.0;   // every complete window: sum of means and of squared means
    double means_sum2 = 0.0;
    std::size_t windows = 0;
  };
  static bool counts(const Scale& s, std::size_t batch);
  std::array<Scale, kBatchSizes.size()> scales_{};
  std::array<double, kLargestBatch> recent_{};  // the run's last readings, a ring
  std::size_t run_n_ = 0;                       // readings in the current run
  std::size_t n_ = 0;  // single residuals: count, sum, sum of squares
  double sum_ = 0.0;
  double sum2_ = 0.0;
};

}  // namespace pdrnav::hde
