// Streams an IMU log through the PDR core one sample at a time and prints each footfall:
//   footfalls <log.csv[.gz]> [sensor profile, default lord-3dm-gx5-25]
// The config is the installed config/pdr-only.yaml; the profile is found by name in the
// "sensors" folder next to it.
#include <cstdio>
#include <exception>
#include <string>

#include "pdrnav/config/run_config.hpp"
#include "pdrnav/core/pdr_core.hpp"
#include "pdrnav/io/imu_log_reader.hpp"
#include "pdrnav/io/sensor_profile_locator.hpp"
#include "pdrnav/pipeline/walker_navigator.hpp"  // effective_pdr_parameters
#include "pdrnav/version.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: footfalls <log> [sensor]\n");
    return 2;
  }
  try {
    const std::string config_file = PDRNAV_CONFIG_DIR "/pdr-only.yaml";
    const pdrnav::RunConfig config = pdrnav::load_run_config(config_file);
    const pdrnav::SensorProfile profile =
        pdrnav::load_sensor_profile(argc > 2 ? argv[2] : "lord-3dm-gx5-25", config_file);
    pdrnav::PdrCore core(pdrnav::effective_pdr_parameters(config, profile));
    pdrnav::ImuLogReader reader(argv[1], profile);

    auto print = [](const pdrnav::Footfall& f) {
      std::printf("footfall %llu t %.3f s east %.3f m north %.3f m heading %.1f deg\n",
                  static_cast<unsigned long long>(f.index), f.t, f.position.x(), f.position.y(),
                  f.heading_rad * 57.29577951308232);
    };
    pdrnav::ImuSample sample;
    while (reader.next(sample))
      if (core.push(sample)) print(core.footfall());
    if (core.finish()) print(core.footfall());
    std::printf("pdrnav %s: %llu footfalls\n", pdrnav::kVersion,
                static_cast<unsigned long long>(core.stats().footfalls));
  } catch (const std::exception& e) {  // ConfigError, InputError, SampleTimeError
    std::fprintf(stderr, "footfalls: %s\n", e.what());
    return 1;
  }
  return 0;
}
