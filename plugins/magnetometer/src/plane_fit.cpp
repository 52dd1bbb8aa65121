#include "pdrnav/magnetometer/plane_fit.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "pdrnav/magnetometer/ellipse_fit.hpp"

namespace pdrnav::magnetometer {

Eigen::Matrix3d rotation_normal_to_z(const Eigen::Vector3d& n) {
  // Eq. 4: r = n x z = [n_y, -n_x, 0]; Eq. 5: theta = arccos(n_z) for a unit n.
  const Eigen::Vector3d r(n.y(), -n.x(), 0.0);
  const double s = r.norm();
  if (s < 1e-15) return n.z() >= 0.0 ? Eigen::Matrix3d::Identity() : Eigen::Matrix3d(Eigen::Vector3d(1, -1, -1).asDiagonal());
  const double theta = std::acos(std::clamp(n.z(), -1.0, 1.0));
  return Eigen::AngleAxisd(theta, r / s).toRotationMatrix();
}

PlaneFit PlaneFitter::fit(std::span<const Eigen::Vector3d> p) const {
  const std::size_t n = p.size();
  if (n < 3) throw std::invalid_argument("plane fit needs at least 3 points");
  const double delta = o_.huber_k * o_.noise_uT;

  PlaneFit out;
  out.weights.assign(n, 1.0);
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d lambda = Eigen::Vector3d::Zero();
  // Least squares of Eq. 2 as the smallest principal axis of the (weighted) centred points;
  // Huber IRLS on the point-plane distances (section 3.4). The first pass is plain LS.
  for (int it = 0; it < o_.max_iterations; ++it) {
    double wsum = 0.0;
    centroid.setZero();
    for (std::size_t i = 0; i < n; ++i) {
      centroid += out.weights[i] * p[i];
      wsum += out.weights[i];
    }
    centroid /= wsum;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d d = p[i] - centroid;
      cov.noalias() += out.weights[i] * d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov / wsum);
    lambda = es.eigenvalues().cwiseMax(0.0);  // ascending
    Eigen::Vector3d nn = es.eigenvectors().col(0);
    if (nn.z() < 0.0) nn = -nn;  // the small rotation, not its flip
    const double moved = std::acos(std::clamp(std::abs(nn.dot(normal)), 0.0, 1.0));
    normal = nn;
    out.iterations = it + 1;
    for (std::size_t i = 0; i < n; ++i) {
      const double d = std::abs(normal.dot(p[i] - centroid));
      out.weights[i] = d <= delta ? 1.0 : delta / d;
    }
    if (it > 0 && moved < o_.tolerance_rad) break;
  }

  out.normal = normal;                       // Eq. 3
  out.offset_uT = -normal.dot(centroid);     // Eq. 2's d
  out.rotation = rotation_normal_to_z(normal);
  out.tilt_rad = std::acos(std::clamp(normal.z(), -1.0, 1.0));
  out.in_plane_ratio = lambda(2) > 0.0 ? std::sqrt(lambda(1) / lambda(2)) : 0.0;
  out.flatness_ratio = lambda(1) > 0.0 ? std::sqrt(lambda(0) / lambda(1)) : 1.0;
  double ss = 0.0;
  std::size_t count = 0;
  std::vector<double> dist(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double d = normal.dot(p[i]) + out.offset_uT;
    dist[i] = d;
    if (out.weights[i] < 1.0) continue;
    ss += d * d;
    ++count;
  }
  out.rms_uT = count ? std::sqrt(ss / static_cast<double>(count)) : 0.0;
  out.robust_sigma_uT = robust_sigma(std::move(dist));
  return out;
}

}  // namespace pdrnav::magnetometer
