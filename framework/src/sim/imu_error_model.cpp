#include "pdrnav/sim/imu_error_model.hpp"

#include <algorithm>
#include <cmath>

namespace pdrnav::sim {

namespace {

void draw(ImuErrorModel::Triad& tr, RandomSource& rng) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      tr.gain(i, j) = (i == j ? 1.0 + rng.gaussian(tr.spec.scale_factor_sigma) : rng.gaussian(tr.spec.misalignment_sigma));
    tr.turn_on_bias[i] = rng.gaussian(tr.spec.bias_turn_on_sigma);
    // Start the Gauss-Markov process in its steady state (the sensor has been on a while).
    tr.instability[i] = rng.gaussian(tr.spec.bias_instability_sigma);
  }
  tr.initial_instability = tr.instability;
}

}  // namespace

ImuErrorModel::ImuErrorModel(const ImuErrorParameters& params, double rate_hz, std::uint64_t seed)
    : enabled_(params.enabled), dt_(1.0 / rate_hz), rng_(seed ^ 0x1A2B3C4D5E6F7788ull) {
  gyro_.spec = params.gyro;
  accel_.spec = params.accel;
  if (enabled_) {
    draw(gyro_, rng_);
    draw(accel_, rng_);
  }
}

Eigen::Vector3d ImuErrorModel::apply(Triad& tr, const Eigen::Vector3d& in) {
  const TriadErrors& e = tr.spec;
  const double phi = std::exp(-dt_ / e.bias_correlation_s);
  const double gm = e.bias_instability_sigma * std::sqrt(1.0 - phi * phi);
  const double rw = e.bias_random_walk * std::sqrt(dt_);
  const double wn = e.noise_density / std::sqrt(dt_);
  Eigen::Vector3d out = tr.gain * in;
  bool clipped = false;
  for (int i = 0; i < 3; ++i) {
    if (gm > 0) tr.instability[i] = phi * tr.instability[i] + rng_.gaussian(gm);
    if (rw > 0) tr.random_walk[i] += rng_.gaussian(rw);
    double x = out[i] + tr.turn_on_bias[i] + tr.instability[i] + tr.random_walk[i] + (wn > 0 ? rng_.gaussian(wn) : 0.0);
    if (e.range > 0 && std::abs(x) > e.range) {
      x = std::copysign(e.range, x);
      clipped = true;
    }
    if (e.lsb > 0) x = e.lsb * std::round(x / e.lsb);
    out[i] = x;
  }
  tr.saturated += clipped ? 1 : 0;
  return out;
}

void ImuErrorModel::apply(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel, Eigen::Vector3d& gyro_out,
                          Eigen::Vector3d& accel_out) {
  if (!enabled_) {
    gyro_out = gyro;
    accel_out = accel;
    return;
  }
  gyro_out = apply(gyro_, gyro);
  accel_out = apply(accel_, accel);
}

}  // namespace pdrnav::sim
