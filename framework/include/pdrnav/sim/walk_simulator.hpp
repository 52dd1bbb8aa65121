#pragma once
// The walk simulator: plans the footsteps of a scenario, then produces one sample at a time
// (constant memory) with the true foot state, the ideal IMU and magnetometer, and the same
// through the sensor error models.
//
//   WalkSimulator sim(Scenario::load("config/scenarios/short.yaml"), {.seed = 7});
//   SimSample s;
//   while (sim.next(s)) use(s.measured, s.truth);
#include <cstdint>
#include <optional>
#include <string>

#include "pdrnav/core/imu_sample.hpp"
#include "pdrnav/sim/foot_trajectory.hpp"
#include "pdrnav/sim/imu_error_model.hpp"
#include "pdrnav/sim/magnetic_environment.hpp"
#include "pdrnav/sim/magnetometer_model.hpp"
#include "pdrnav/sim/random_source.hpp"
#include "pdrnav/sim/scenario.hpp"

namespace pdrnav::sim {

struct SimulationOptions {
  std::optional<std::uint64_t> seed;  // default: the scenario's
  std::optional<double> rate_hz;      // default: the scenario's (60-1000)
  bool ideal = false;                 // switch every sensor error off
  std::optional<ImuSampling> sampling;  // default: the scenario's imu.sampling (point)
  std::optional<double> dropouts_per_minute;  // default: the scenario's imu.dropouts.per_minute (0)
  std::string igrf_coefficients;      // default: locate_igrf_coefficients()
};

struct SimSample {
  ImuSample ideal;     // exact body rate, specific force and field
  ImuSample measured;  // through the error models
  FootState truth;
  double heading_deg = 0.0;  // compass heading of body x
  bool dropped = false;      // lost on the way to the logger (imu.dropouts): not in imu.csv
};

// One dropout (imu.dropouts), [t_start, t_end).
struct Dropout {
  double t_start = 0.0, t_end = 0.0;
};

class WalkSimulator {
 public:
  WalkSimulator(Scenario scenario, const SimulationOptions& options = {});
  bool next(SimSample& s);

  const Scenario& scenario() const { return scenario_; }
  std::uint64_t seed() const { return seed_; }
  double rate_hz() const { return rate_; }
  double decimal_year() const { return year_; }
  std::uint64_t sample_count() const { return count_; }
  std::uint64_t samples_done() const { return i_; }
  double duration() const { return trajectory_.duration(); }
  const std::vector<Footstep>& footsteps() const { return trajectory_.footsteps(); }
  const MagneticEnvironment& environment() const { return environment_; }
  const ImuErrorModel& imu_errors() const { return imu_; }
  const MagnetometerModel& magnetometer() const { return mag_; }
  // The dropouts so far (all of them once next() has returned false).
  const std::vector<Dropout>& dropouts() const { return dropouts_; }

 private:
  void next_dropout(double after_t);

  Scenario scenario_;
  std::uint64_t seed_;
  double rate_;
  double year_;
  FootTrajectory trajectory_;
  MagneticEnvironment environment_;
  ImuErrorModel imu_;
  MagnetometerModel mag_;
  std::uint64_t count_ = 0, i_ = 0;
  // Its own random stream, so the sensor errors of a seed are the same with or without.
  RandomSource dropout_random_;
  Dropout next_drop_{-1.0, -1.0};
  std::vector<Dropout> dropouts_;
};

}  // namespace pdrnav::sim
