// ImuLogReader through the bundled sensor profiles (config/sensors: LORD 3DM-GX5-25 with its
// prefixed header, x-io NGIMU, headerless OpenShoe with rate_hz time), each input read with
// every profile, strict and lenient. Oracle: no crash or undocumented exception.
// Reads use a 4 KiB block: under ASan the default 1 MiB buffer costs ~4 ms of page faults per
// reader, 30x the parse; imu_log_blocks checks that the block size changes nothing.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "imu_replay.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pdrnav_fuzz;
  static const std::vector<pdrnav::SensorProfile> profiles = shipped_profiles({"lord-3dm-gx5-25", "xio-ngimu", "openshoe"});
  const std::string path = write_file("imu.csv", data, size);
  for (const auto& profile : profiles) {
    for (const bool skip : {false, true}) {
      pdrnav::ImuLogReaderOptions options;
      options.skip_bad_rows = skip;
      options.block_size = 4096;
      const ImuReplay r = replay_imu_log(path, profile, options);
      require(r.rows_skipped == 0 || !r.first_skip_reason.empty(), "rows skipped without a reason");
    }
  }
  return 0;
}
