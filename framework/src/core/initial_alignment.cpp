#include "pdrnav/core/initial_alignment.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pdrnav {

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

InitialAlignment::InitialAlignment(const AlignmentParameters& params, double nominal_gravity_mps2)
    : params_(params), gravity_(nominal_gravity_mps2) {}

void InitialAlignment::restart() {
  window_.clear();
  ++restarts_;
}

bool InitialAlignment::push(const ImuSample& s) {
  const bool still = s.gyro.norm() <= params_.max_gyro_rad_s &&
                     std::abs(s.accel.norm() - gravity_) <= params_.max_accel_dev_mps2;
  if (!still) {
    if (!window_.empty()) restart();
    return false;
  }
  window_.push_back(s);
  return window_.size() >= 8 && window_.back().t - window_.front().t >= params_.duration_s;
}

AlignmentResult InitialAlignment::result() const {
  AlignmentResult r;
  Eigen::Vector3d f = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
  for (const auto& s : window_) {
    f += s.accel;
    w += s.gyro;
  }
  const double n = static_cast<double>(std::max<std::size_t>(window_.size(), 1));
  f /= n;
  w /= n;
  double roll = 0, pitch = 0;
  tilt_from_specific_force(f, roll, pitch);
  const double yaw_enu = std::numbers::pi / 2 - params_.initial_heading_deg * std::numbers::pi / 180.0;
  r.q_nb = quaternion_from_euler(roll, pitch, yaw_enu);
  r.gyro_bias = w;
  r.gravity_mps2 = f.norm();
  std::vector<double> dts;
  for (std::size_t i = 1; i < window_.size(); ++i) {
    const double dt = window_[i].t - window_[i - 1].t;
    if (dt > 0) dts.push_back(dt);
  }
  if (!dts.empty()) {
    std::nth_element(dts.begin(), dts.begin() + dts.size() / 2, dts.end());
    r.nominal_dt_s = dts[dts.size() / 2];
  }
  r.t_end = window_.empty() ? 0.0 : window_.back().t;
  return r;
}

}  // namespace pdrnav
