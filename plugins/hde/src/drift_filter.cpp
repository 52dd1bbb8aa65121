#include "pdrnav/hde/drift_filter.hpp"

#include <algorithm>
#include <cmath>

#include "pdrnav/sdk/angles.hpp"

namespace pdrnav::hde {
namespace {
using angles::wrap_pi;
}  // namespace

DriftFilter::DriftFilter(const DriftFilterParams& p) : p_(p) {
  P_(1, 1) = p_.drift_prior_sigma_rad_s * p_.drift_prior_sigma_rad_s;
}

void DriftFilter::follow(double correction_rad, double variance_rad2) {
  const double dd = P_(1, 1), bb = P_(3, 3);
  P_.setZero();
  P_(0, 0) = std::max(0.0, variance_rad2);
  P_(1, 1) = dd;
  P_(3, 3) = bb;
  x_(0) = wrap_pi(correction_rad);
  x_(2) = 0.0;
  has_leg_ = false;
}

void DriftFilter::follow_drift(double drift_rad_s, double variance) {
  if (!std::isfinite(drift_rad_s) || !(variance >= 0.0) || !std::isfinite(variance)) return;
  for (int i = 0; i < 4; ++i) P_(1, i) = P_(i, 1) = 0.0;
  P_(1, 1) = variance;
  x_(1) = drift_rad_s;
}

void DriftFilter::predict(double dt, double heading_noise_rad2, double offset_noise_rad2) {
  if (!(dt > 0.0) || !std::isfinite(dt)) dt = 0.0;
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 1) = dt;
  x_(0) = wrap_pi(x_(0) + x_(1) * dt);
  // Exact discretisation of a random walk of d integrating into c, plus white heading noise.
  const double qd = p_.drift_walk_rad_s_sqrt_s * p_.drift_walk_rad_s_sqrt_s;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  Q(0, 0) = qd * dt * dt * dt / 3.0 + std::max(0.0, heading_noise_rad2);
  Q(0, 1) = Q(1, 0) = qd * dt * dt / 2.0;
  Q(1, 1) = qd * dt;
  if (offset_started_) Q(3, 3) = std::max(0.0, offset_noise_rad2);
  P_ = F * P_ * F.transpose() + Q;
  P_ = 0.5 * (P_ + P_.transpose());
}

void DriftFilter::shift_correction(double dc) { x_(0) = wrap_pi(x_(0) + dc); }
void DriftFilter::shift_drift(double dd) { x_(1) += dd; }

void DriftFilter::start_leg(double theta, double variance) {
  P_.row(2).setZero();
  P_.col(2).setZero();
  P_(2, 2) = variance;
  x_(2) = wrap_pi(theta);
  has_leg_ = true;
}

void DriftFilter::start_leg_from_stride(double psi, double r, double age) {
  // theta_hat = psi + c_hat - age d_hat: its error is v + e_c - age e_d.
  P_.row(2).setZero();
  P_.col(2).setZero();
  const Eigen::Matrix2d Pcd = P_.topLeftCorner<2, 2>();
  const Eigen::RowVector2d g(1.0, -age);
  const Eigen::RowVector2d cross = g * Pcd;
  P_(2, 0) = P_(0, 2) = cross(0);
  P_(2, 1) = P_(1, 2) = cross(1);
  P_(2, 3) = P_(3, 2) = P_(0, 3) - age * P_(1, 3);
  P_(2, 2) = (g * Pcd * g.transpose())(0, 0) + r;
  x_(2) = wrap_pi(psi + x_(0) - age * x_(1));
  has_leg_ = true;
}

double DriftFilter::innovation(double psi, double age) const { return wrap_pi(psi - (x_(2) - x_(0) + x_(1) * age)); }

double DriftFilter::innovation_variance(double r, double age) const {
  const Eigen::RowVector4d H(-1.0, age, 1.0, 0.0);
  return (H * P_ * H.transpose())(0, 0) + r;
}

void DriftFilter::update(double psi, double r, double age) {
  apply(Eigen::RowVector4d(-1.0, age, 1.0, 0.0), innovation(psi, age), r);
}

void DriftFilter::observe_drift(double d, double r) { apply(Eigen::RowVector4d(0.0, 1.0, 0.0, 0.0), d - x_(1), r); }

void DriftFilter::start_offset(double z, double r) {
  // b_hat = z - c_hat: its error is v - e_c.
  P_.row(3) = -P_.row(0);
  P_.col(3) = -P_.col(0);
  P_(3, 3) = P_(0, 0) + std::max(0.0, r);
  x_(3) = wrap_pi(z - x_(0));
  offset_started_ = true;
}

void DriftFilter::forget_offset() {
  P_.row(3).setZero();
  P_.col(3).setZero();
  x_(3) = 0.0;
  offset_started_ = false;
}

double DriftFilter::offset_innovation(double z) const { return wrap_pi(z - x_(0) - x_(3)); }

double DriftFilter::offset_innovation_variance(double r) const {
  return P_(0, 0) + 2.0 * P_(0, 3) + P_(3, 3) + r;
}

void DriftFilter::observe_offset(double z, double r) {
  apply(Eigen::RowVector4d(1.0, 0.0, 0.0, 1.0), offset_innovation(z), r);
}

void DriftFilter::apply(const Eigen::RowVector4d& H, double nu, double r) {
  const double S = (H * P_ * H.transpose())(0, 0) + r;
  if (!(S > 0.0) || !std::isfinite(nu)) return;
  const Eigen::Vector4d K = P_ * H.transpose() / S;
  x_ += K * nu;
  const Eigen::Matrix4d IKH = Eigen::Matrix4d::Identity() - K * H;  // Joseph form
  P_ = IKH * P_ * IKH.transpose() + K * r * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
  wrap_angles();
}

void DriftFilter::inflate_correction_variance(double add) { P_(0, 0) += std::max(0.0, add); }

void DriftFilter::wrap_angles() {
  x_(0) = wrap_pi(x_(0));
  x_(2) = wrap_pi(x_(2));
  x_(3) = wrap_pi(x_(3));
}

}  // namespace pdrnav::hde
