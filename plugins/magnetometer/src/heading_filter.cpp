#include "pdrnav/magnetometer/heading_filter.hpp"

#include <cmath>
#include <numbers>

#include "pdrnav/sdk/angles.hpp"

namespace pdrnav::magnetometer {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
using angles::wrap_pi;
using angles::wrap_two_pi;

}  // namespace

HeadingKalmanFilter::HeadingKalmanFilter(const HeadingFilterParams& params) : p_(params) {
  reset();
}

void HeadingKalmanFilter::reset() {
  x_.setZero();
  P_.setZero();
  const double sb = p_.bias_prior_sigma_deg_s * kDeg;
  P_(1, 1) = sb * sb;
  seeded_ = false;
  consecutive_rejections_ = 0;
  last_innovation_ = last_nis_ = 0.0;
}

void HeadingKalmanFilter::seed(double heading_rad, double heading_variance_rad2) {
  if (!std::isfinite(heading_rad) || !(heading_variance_rad2 >= 0.0)) {
    ++stats_.invalid_inputs;
    return;
  }
  x_(0) = wrap_two_pi(heading_rad);
  P_(0, 0) = heading_variance_rad2;
  P_(0, 1) = P_(1, 0) = 0.0;
  seeded_ = true;
  consecutive_rejections_ = 0;
}

void HeadingKalmanFilter::predict(double dpsi, double dt) {
  if (!std::isfinite(dpsi) || !std::isfinite(dt) || dt < 0.0) {
    ++stats_.invalid_inputs;
    return;
  }
  ++stats_.predictions;
  // Eqs. 16-17: A = [1 -dt; 0 1], B = [1; 0], u = dPsi_PDR.
  Eigen::Matrix2d A;
  A << 1.0, -dt, 0.0, 1.0;
  x_(0) = wrap_two_pi(x_(0) - dt * x_(1) + dpsi);
  // Eq. 18. Q is the exact discretisation of white heading noise q_h plus a bias random walk
  // q_b over dt (the bias integrates into the heading, hence the dt^3/3 and cross terms),
  // plus the turn's share q_t (turn_noise_fraction), which the paper leaves out.
  const double qh = p_.heading_process_noise_deg2_s * kDeg * kDeg;
  const double sb = p_.bias_random_walk_deg_s_sqrt_s * kDeg;
  const double qb = sb * sb;
  Eigen::Matrix2d Q;
  const double qt = (p_.turn_noise_fraction * dpsi) * (p_.turn_noise_fraction * dpsi);
  Q << qh * dt + qb * dt * dt * dt / 3.0 + qt, -qb * dt * dt / 2.0,
       -qb * dt * dt / 2.0, qb * dt;
  P_ = A * P_ * A.transpose() + Q;
  P_(0, 1) = P_(1, 0) = 0.5 * (P_(0, 1) + P_(1, 0));
}

UpdateOutcome HeadingKalmanFilter::update(double z) {
  const double r = p_.mag_heading_sigma_deg * kDeg;
  return update(z, r * r);
}

UpdateOutcome HeadingKalmanFilter::update(double z, double R) {
  if (!std::isfinite(z) || !std::isfinite(R) || R <= 0.0) {
    ++stats_.invalid_inputs;
    return UpdateOutcome::invalid;
  }
  if (!seeded_) {
    // No heading yet: the measurement is it (the bias keeps its prior).
    seed(z, R);
    last_innovation_ = last_nis_ = 0.0;
    return UpdateOutcome::seeded;
  }
  // Eq. 19, H = [1 0]; the innovation is wrapped so 359 vs 1 deg is -2 deg, not 358.
  const double nu = wrap_pi(z - x_(0));
  const double S = P_(0, 0) + R;  // H P H^T + R
  last_innovation_ = nu;
  last_nis_ = nu * nu / S;
  bool forced = false;
  if (p_.gate_enabled && last_nis_ > p_.gate_chi2) {
    if (p_.gate_max_consecutive_rejections == 0 ||
        consecutive_rejections_ < p_.gate_max_consecutive_rejections) {
      ++consecutive_rejections_;
      ++stats_.gate_rejections;
      return UpdateOutcome::rejected;
    }
    // The state, not the magnetometer, is the suspect now: admit that much heading
    // uncertainty so Eq. 20 gives the measurement its weight (otherwise K stays tiny and the
    // gate rejects the next one again).
    P_(0, 0) += nu * nu;
    forced = true;
  }
  consecutive_rejections_ = 0;
  // Eq. 20: K = P H^T (H P H^T + R)^-1, i.e. the first column of P over S.
  const Eigen::Vector2d K = P_.col(0) / (P_(0, 0) + R);
  // Eq. 21, then the heading back into [0, 2pi).
  x_ += K * nu;
  x_(0) = wrap_two_pi(x_(0));
  // Eq. 22 in Joseph form (same value, stays symmetric and positive): (I-KH) P (I-KH)^T + K R K^T.
  Eigen::Matrix2d IKH = Eigen::Matrix2d::Identity();
  IKH.col(0) -= K;
  P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();
  ++stats_.updates_applied;
  if (forced) ++stats_.forced_updates;
  return forced ? UpdateOutcome::forced : UpdateOutcome::applied;
}

}  // namespace pdrnav::magnetometer
