#include "pdrnav/core/zero_velocity_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pdrnav {

namespace {
constexpr int kBlocks = 16;
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

int shoe_window_samples(double window_s, double sample_rate_hz) {
  return std::max(3, static_cast<int>(std::lround(window_s * sample_rate_hz)) | 1);
}

double shoe_statistic(const Eigen::Vector3d* gyro, const Eigen::Vector3d* accel, int n, int stride,
                      double gravity_mps2, const DetectorParameters& params) {
  // sum |a_k - g u|^2 = sum |a_k|^2 - 2 g |sum a_k| + W g^2 with u = mean(a)/|mean(a)|.
  Eigen::Vector3d sum_a = Eigen::Vector3d::Zero();
  double sum_a2 = 0.0, sum_w2 = 0.0;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d& a = accel[k * stride];
    sum_a += a;
    sum_a2 += a.squaredNorm();
    sum_w2 += gyro[k * stride].squaredNorm();
  }
  const double g = gravity_mps2;
  const double acc = sum_a2 - 2.0 * g * sum_a.norm() + n * g * g;
  const double inv_var_a = 1.0 / (params.sigma_accel_mps2 * params.sigma_accel_mps2);
  const double inv_var_w = 1.0 / (params.sigma_gyro_rad_s * params.sigma_gyro_rad_s);
  return (std::max(acc, 0.0) * inv_var_a + sum_w2 * inv_var_w) / n;
}

ZeroVelocityDetector::ZeroVelocityDetector(const DetectorParameters& params, double sample_rate_hz,
                                           double gravity_mps2)
    : params_(params),
      window_(shoe_window_samples(params.window_s, sample_rate_hz)),
      gravity_(gravity_mps2),
      log_base_(std::log10(params.threshold)),
      log_max_(std::log10(std::max(params.threshold, params.adaptive_max_threshold))),
      block_samples_(std::max(1, static_cast<int>(std::lround(params.adaptive_horizon_s * sample_rate_hz / kBlocks)))),
      block_min_(kBlocks, kInf),
      block_max_(kBlocks, -kInf),
      run_min_(kInf),
      run_max_(-kInf),
      hist_min_(kInf),
      hist_max_(-kInf) {}

double ZeroVelocityDetector::statistic(const Eigen::Vector3d* gyro, const Eigen::Vector3d* accel, int stride) const {
  return shoe_statistic(gyro, accel, window_, stride, gravity_, params_);
}

void ZeroVelocityDetector::update_memory(double log_t) {
  run_min_ = std::min(run_min_, log_t);
  run_max_ = std::max(run_max_, log_t);
  if (++block_fill_ < block_samples_) return;
  block_min_[block_next_] = run_min_;
  block_max_[block_next_] = run_max_;
  block_next_ = (block_next_ + 1) % kBlocks;
  blocks_full_ = std::min<std::size_t>(blocks_full_ + 1, kBlocks);
  hist_min_ = *std::min_element(block_min_.begin(), block_min_.end());
  hist_max_ = *std::max_element(block_max_.begin(), block_max_.end());
  run_min_ = kInf;
  run_max_ = -kInf;
  block_fill_ = 0;
}

ZeroVelocityDetector::Decision ZeroVelocityDetector::decide(double t_statistic) {
  const double log_t = std::log10(std::max(t_statistic, 1e-300));
  update_memory(log_t);
  double log_gamma = log_base_;
  if (params_.adaptive) {
    const double valley = std::min(hist_min_, run_min_);
    const double peak = std::max(hist_max_, run_max_);
    if (std::isfinite(valley) && std::isfinite(peak)) {
      log_gamma = std::clamp(valley + params_.adaptive_fraction * (peak - valley), log_base_, log_max_);
    }
  }
  return Decision{log_t < log_gamma, t_statistic, std::pow(10.0, log_gamma)};
}

}  // namespace pdrnav
