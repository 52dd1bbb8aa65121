#include "pdrnav/sim/magnetometer_model.hpp"

#include <cmath>

#include "pdrnav/core/strapdown.hpp"

namespace pdrnav::sim {

namespace {

// Salts keep the streams apart: a sensor_seed equal to the run seed must not replay the
// sensor's draws as its noise.
constexpr std::uint64_t kRunSalt = 0x5DEECE66D1234567ull;
constexpr std::uint64_t kSensorSalt = 0x9E3779B97F4A7C15ull;

}  // namespace

MagnetometerModel::MagnetometerModel(const MagnetometerParameters& params, std::uint64_t seed)
    : p_(params), rng_(seed ^ kRunSalt) {
  if (!p_.enabled) return;
  if (p_.sensor_seed) {
    RandomSource sensor(*p_.sensor_seed ^ kSensorSalt);
    draw_sensor(sensor);
  } else {
    draw_sensor(rng_);  // the noise stream continues after these draws, as it always has
  }
}

void MagnetometerModel::draw_sensor(RandomSource& rng) {
  for (int i = 0; i < 3; ++i) hard_[i] = rng.gaussian(p_.hard_iron_sigma_uT);
  if (p_.hard_iron_given) hard_ = p_.hard_iron_uT;
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) soft_(i, j) = soft_(j, i) = (i == j ? 1.0 : 0.0) + rng.gaussian(p_.soft_iron_sigma);
  const Eigen::Vector3d theta(rng.gaussian(p_.misalignment_sigma_rad), rng.gaussian(p_.misalignment_sigma_rad),
                              rng.gaussian(p_.misalignment_sigma_rad));
  mis_ = quaternion_from_rotation_vector(theta).toRotationMatrix();
  gain_ = mis_ * soft_;
}

Eigen::Vector3d MagnetometerModel::apply(const Eigen::Vector3d& b) {
  if (!p_.enabled) return b;
  Eigen::Vector3d m = gain_ * b + hard_;
  bool clipped = false;
  for (int i = 0; i < 3; ++i) {
    double x = m[i] + rng_.gaussian(p_.noise_uT);
    if (p_.range_uT > 0 && std::abs(x) > p_.range_uT) {
      x = std::copysign(p_.range_uT, x);
      clipped = true;
    }
    if (p_.lsb_uT > 0) x = p_.lsb_uT * std::round(x / p_.lsb_uT);
    m[i] = x;
  }
  saturated_ += clipped ? 1 : 0;
  return m;
}

}  // namespace pdrnav::sim
