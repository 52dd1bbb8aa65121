#pragma once
// Stance detection for the ZUPT: the SHOE / GLRT statistic (Skog et al. 2010)
//   T = (1/W) sum_k |a_k - g a_mean/|a_mean||^2 / sa^2 + |w_k|^2 / sw^2
// over a window of W samples centred on the sample being decided, compared with a threshold
// that adapts to the gait. A fixed gamma either misses the short stances of a brisk walk or
// calls the swing of a slow one still; the adaptive gamma follows the recent valley (stance)
// and peak (swing) of log10 T, both remembered over about one gait cycle, and sits a fixed
// fraction between them. It never drops below the classic gamma, so slow walking and
// standing behave exactly as plain SHOE. Everything is causal: only the window looks ahead.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "pdrnav/core/pdr_parameters.hpp"

namespace pdrnav {

// Samples in the SHOE window at a sample rate: odd, at least 3.
int shoe_window_samples(double window_s, double sample_rate_hz);
// The SHOE statistic T over n samples given oldest first, every stride-th element.
double shoe_statistic(const Eigen::Vector3d* gyro, const Eigen::Vector3d* accel, int n, int stride,
                      double gravity_mps2, const DetectorParameters& params);

class ZeroVelocityDetector {
 public:
  struct Decision {
    bool still = false;
    double statistic = 0.0;  // T
    double threshold = 0.0;  // gamma in force
  };

  ZeroVelocityDetector(const DetectorParameters& params, double sample_rate_hz, double gravity_mps2);

  int window_samples() const { return window_; }
  // Samples between the newest one pushed and the one a decision is about.
  int delay_samples() const { return window_ / 2; }

  // Statistic of the window given oldest first (window_samples() entries).
  double statistic(const Eigen::Vector3d* gyro, const Eigen::Vector3d* accel, int stride) const;
  // Decides the window's centre sample and updates the adaptive threshold.
  Decision decide(double t_statistic);

 private:
  void update_memory(double log_t);

  DetectorParameters params_;
  int window_;
  double gravity_;
  double log_base_, log_max_;
  // Valley/peak memory in blocks: the horizon min/max is the extreme over the finished blocks
  // plus the running block, an O(1) sliding extreme without per-sample allocation.
  int block_samples_;
  int block_fill_ = 0;
  std::vector<double> block_min_, block_max_;
  std::size_t block_next_ = 0;
  std::size_t blocks_full_ = 0;
  double run_min_, run_max_;
  double hist_min_, hist_max_;
};

}  // namespace pdrnav
