#pragma once
// A seeded random source whose sequence is fixed by this code alone (xoshiro256** seeded
// through splitmix64, Gaussian by Box-Muller), so a seed gives the same simulated walk on
// every platform and standard library (std::normal_distribution is implementation-defined).
#include <cstdint>

namespace pdrnav::sim {

class RandomSource {
 public:
  explicit RandomSource(std::uint64_t seed);
  std::uint64_t next_u64();
  double uniform();                      // [0, 1)
  double uniform(double lo, double hi);  // [lo, hi)
  double gaussian();                     // N(0, 1)
  double gaussian(double sigma) { return sigma * gaussian(); }

 private:
  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace pdrnav::sim
