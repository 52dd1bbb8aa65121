#pragma once
// Runs a WalkSimulator to the end and writes, streaming (constant memory):
//   DIR/imu.csv        canonical IMU CSV with mag (the measured sensor);
//   DIR/truth.csv      t,x,y,z,heading_deg,stance,context at every sample (sensor position
//                      ENU from its start, compass heading of body x, stance 0/1);
//   DIR/footfalls.csv  index,t,x,y,z,heading_deg,context,anomaly_uT,anomaly_heading_deg: one
//                      row per stance, t = its end; the anomaly's |B - B_earth| and turn of
//                      the horizontal field there (the truth for a disturbance detector);
//   DIR/meta.json      seed, rate, site, IGRF field, the true sensor errors and magnetometer
//                      calibration, the anomalies, context intervals, calibration circles.
// Formats: docs/simulator.md.
#include <cstdint>
#include <functional>
#include <string>

#include "pdrnav/sim/walk_simulator.hpp"

namespace pdrnav::sim {

struct SimulationSummary {
  std::uint64_t samples = 0;
  std::uint64_t footfalls = 0;
  double duration_s = 0.0;
  double distance_m = 0.0;  // horizontal, between footsteps
  double climb_m = 0.0;     // total ascent
  std::uint64_t dropped_samples = 0;  // not written to imu.csv (imu.dropouts)
  double wall_s = 0.0;
};

class SimulationWriter {
 public:
  // progress(fraction) is called every few thousand samples.
  static SimulationSummary run(WalkSimulator& sim, const std::string& dir,
                               const std::function<void(double)>& progress = {});
  // The meta.json document (also written by run()).
  static std::string meta_json(const WalkSimulator& sim, const SimulationSummary& summary);
};

}  // namespace pdrnav::sim
