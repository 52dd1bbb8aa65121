#pragma once
// The inertial sensor's errors, drawn once per run from the seed and then applied sample by
// sample: measured = (I + diag(scale) + misalignment) true + turn-on bias + Gauss-Markov bias
// instability + bias random walk + white noise, saturated at +-range, quantised to the LSB.
// White noise of density N (per sqrt(Hz)) has std N sqrt(rate) at the sampling rate.
#include <cstdint>

#include <Eigen/Core>

#include "pdrnav/sim/random_source.hpp"
#include "pdrnav/sim/scenario.hpp"

namespace pdrnav::sim {

class ImuErrorModel {
 public:
  struct Triad {
    TriadErrors spec;
    Eigen::Matrix3d gain = Eigen::Matrix3d::Identity();  // I + scale + misalignment
    Eigen::Vector3d turn_on_bias = Eigen::Vector3d::Zero();
    Eigen::Vector3d instability = Eigen::Vector3d::Zero();  // current Gauss-Markov state
    Eigen::Vector3d initial_instability = Eigen::Vector3d::Zero();  // its state at t = 0
    Eigen::Vector3d random_walk = Eigen::Vector3d::Zero();  // current random-walk state
    std::uint64_t saturated = 0;                            // samples clipped on any axis
    Eigen::Vector3d bias() const { return turn_on_bias + instability + random_walk; }
  };

  // enabled = false: the ideal sensor (output equals input).
  ImuErrorModel(const ImuErrorParameters& params, double rate_hz, std::uint64_t seed);
  void apply(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel, Eigen::Vector3d& gyro_out,
             Eigen::Vector3d& accel_out);
  bool enabled() const { return enabled_; }
  const Triad& gyro() const { return gyro_; }
  const Triad& accel() const { return accel_; }

 private:
  Eigen::Vector3d apply(Triad& tr, const Eigen::Vector3d& in);
  bool enabled_;
  double dt_;
  RandomSource rng_;
  Triad gyro_, accel_;
};

}  // namespace pdrnav::sim
