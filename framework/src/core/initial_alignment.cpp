#include "pdrnav/core/initial_alignment.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pdrnav/core/zero_velocity_detector.hpp"

namespace pdrnav {

namespace {
constexpr std::size_t kRateSamples = 9;  // intervals that fix the nominal rate before anything is decided

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}
}  // namespace

void tilt_from_specific_force(const Eigen::Vector3d& f, double& roll, double& pitch) {
  // At rest f_b = R^T (0, 0, g) = g (-sin(pitch), sin(roll) cos(pitch), cos(roll) cos(pitch)).
  roll = std::atan2(f.y(), f.z());
  pitch = std::atan2(-f.x(), std::hypot(f.y(), f.z()));
}

Eigen::Quaterniond quaternion_from_euler(double roll, double pitch, double yaw_enu) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_enu, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

InitialAlignment::InitialAlignment(const AlignmentParameters& alignment, const DetectorParameters& detector,
                                   const FilterParameters& filter, double nominal_gravity_mps2)
    : params_(alignment), detector_(detector), filter_(filter), gravity_(nominal_gravity_mps2) {}

void InitialAlignment::restart_run() {
  if (run_n_ > 0) ++restarts_;
  run_n_ = 0;
  run_f_.setZero();
  run_f2_ = 0.0;
  run_dts_.clear();
}

bool InitialAlignment::push(const ImuSample& s, double dt) {
  if (window_ == 0) {
    // The window's length depends on the rate: learn it from the first intervals.
    if (!ring_.empty() && dt > 0) first_dts_.push_back(dt);
    ring_.push_back({s, dt});
    if (first_dts_.size() < kRateSamples) return false;
    const double rate = 1.0 / median(first_dts_);
    window_ = shoe_window_samples(detector_.window_s, rate);
    // Keep the newest window (fewer samples than that: wait for more).
    if (ring_.size() > static_cast<std::size_t>(window_)) ring_.erase(ring_.begin(), ring_.end() - window_);
  } else {
    ring_.push_back({s, dt});
    if (ring_.size() > static_cast<std::size_t>(window_)) ring_.erase(ring_.begin());
  }
  if (ring_.size() < static_cast<std::size_t>(window_)) return false;

  window_gyro_.resize(window_);
  window_accel_.resize(window_);
  for (int k = 0; k < window_; ++k) {
    window_gyro_[k] = ring_[k].sample.gyro;
    window_accel_[k] = ring_[k].sample.accel;
  }
  const bool still =
      shoe_statistic(window_gyro_.data(), window_accel_.data(), window_, 1, gravity_, detector_) < detector_.threshold;
  const auto& centre = ring_[window_ / 2];
  if (still) {
    if (run_n_ == 0) run_t0_ = centre.sample.t;
    ++run_n_;
    run_t1_ = centre.sample.t;
    run_f_ += centre.sample.accel;
    run_f2_ += centre.sample.accel.squaredNorm();
    if (centre.dt > 0) run_dts_.push_back(centre.dt);
    if (run_t1_ - run_t0_ >= params_.duration_s) {
      finish(false);
      return aligned_ok_;
    }
    return false;
  }
  // The still run ended: long enough to be a stance, it aligns (a walk that started moving).
  if (run_n_ > 0 && run_t1_ - run_t0_ >= params_.min_stance_s) {
    finish(true);
    return aligned_ok_;
  }
  restart_run();
  return false;
}

void InitialAlignment::finish(bool in_motion) {
  const Eigen::Vector3d f = run_f_ / static_cast<double>(run_n_);
  // A still period that is not level with gravity is not a foot on the ground (a vehicle,
  // a drop): start again.
  if (std::abs(f.norm() - gravity_) > params_.max_accel_dev_mps2) {
    aligned_ok_ = false;
    restart_run();
    return;
  }
  AlignmentResult& r = result_;
  double roll = 0, pitch = 0;
  tilt_from_specific_force(f, roll, pitch);
  const double yaw_enu = std::numbers::pi / 2 - params_.initial_heading_deg * std::numbers::pi / 180.0;
  r.q_nb = quaternion_from_euler(roll, pitch, yaw_enu);
  r.gravity_mps2 = f.norm();
  // Tilt uncertainty: the configured floor, or what the scatter of the specific force over
  // the period allows (a stance of a rolling foot is shakier than a rest).
  const double scatter = std::sqrt(std::max(0.0, run_f2_ / run_n_ - f.squaredNorm()) / 3.0);
  r.tilt_sigma_rad = std::max(filter_.initial_tilt_sigma_rad, std::atan2(scatter, f.norm()));
  r.nominal_dt_s = median(run_dts_.empty() ? first_dts_ : run_dts_);
  r.t_start = run_t0_;
  r.t_end = run_t1_;
  r.in_motion = in_motion;
  // What the window looked ahead of the last still sample is navigated next.
  r.pending.assign(ring_.begin() + window_ / 2 + 1, ring_.end());
  aligned_ok_ = true;
}

}  // namespace pdrnav
