#pragma once
// Publishes an IMU log as a live walker's batches (`pdrnav replay`): read with the sensor's
// profile (so the batches are SI, body FLU, as a node expects), paced at the log's own time
// scaled by `speed`, ended with an end_of_stream batch, and not left before the node has
// acknowledged every batch (reliable QoS).
#include <cstdint>
#include <functional>
#include <string>

#include "pdrnav/io/sensor_profile.hpp"
#include "pdrnav/live/dds_participant.hpp"

namespace pdrnav::live {

struct ImuLogPublisherOptions {
  std::string input;
  SensorProfile profile = SensorProfile::canonical();
  std::string walker;
  double speed = 1.0;        // 1 = real time; 0 = as fast as possible
  std::size_t batch = 20;    // samples per batch (<= 256)
  double wait_s = 10.0;      // for a matched reader before the first batch
  std::string imu_qos = "imu";
  DdsOptions dds;
  std::function<void(double)> progress;  // fraction of the file read (never for a stream)
  std::function<bool()> stop;            // true: stop at the next batch
};

struct ImuLogPublisherSummary {
  std::uint64_t samples = 0, batches = 0, write_failures = 0;
  double duration_s = 0.0, wall_s = 0.0;
  bool matched = false, stopped = false;
};

// Throws InputError for a bad log (after the batches before it were sent), ConfigError for
// bad DDS options.
ImuLogPublisherSummary publish_imu_log(const ImuLogPublisherOptions& o);

}  // namespace pdrnav::live
