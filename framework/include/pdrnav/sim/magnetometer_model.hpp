#pragma once
// The magnetometer's errors, drawn once per run: m = A S b + h + noise, where b is the field
// in the IMU body frame, S = I + E the soft-iron matrix (E symmetric), A a small rotation
// (the magnetometer's misalignment to the IMU axes) and h the hard iron; then saturated and
// quantised. A calibration recovers h and the product A S.
// h, S and A come from the run seed, or from params.sensor_seed alone when it is set (one
// physical sensor across runs); the noise always comes from the run seed.
#include <cstdint>

#include <Eigen/Core>

#include "pdrnav/sim/random_source.hpp"
#include "pdrnav/sim/scenario.hpp"

namespace pdrnav::sim {

class MagnetometerModel {
 public:
  MagnetometerModel(const MagnetometerParameters& params, std::uint64_t seed);
  Eigen::Vector3d apply(const Eigen::Vector3d& b_body_uT);
  bool enabled() const { return p_.enabled; }
  const MagnetometerParameters& parameters() const { return p_; }
  const Eigen::Vector3d& hard_iron_uT() const { return hard_; }
  const Eigen::Matrix3d& soft_iron() const { return soft_; }
  const Eigen::Matrix3d& misalignment() const { return mis_; }
  std::uint64_t saturated() const { return saturated_; }

 private:
  void draw_sensor(RandomSource& rng);  // h, S, A

  MagnetometerParameters p_;
  RandomSource rng_;
  Eigen::Vector3d hard_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d soft_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d mis_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d gain_ = Eigen::Matrix3d::Identity();
  std::uint64_t saturated_ = 0;
};

}  // namespace pdrnav::sim
