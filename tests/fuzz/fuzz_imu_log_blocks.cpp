// ImuLogReader with tiny read blocks (ImuLogReaderOptions::block_size 1, 2, 3, 7), so every
// line, the UTF-8 BOM, the gzip magic and the gzip stream cross buffer refills. Oracle
// (differential): the result is identical, bit for bit and message for message, to the
// default 1 MiB block (a corrupt gzip stream excepted, see describe_difference), for the
// canonical profile and for the LORD and OpenShoe profiles.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "imu_replay.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pdrnav_fuzz;
  static const std::vector<pdrnav::SensorProfile> profiles = [] {
    std::vector<pdrnav::SensorProfile> v{pdrnav::SensorProfile::canonical()};
    for (auto& p : shipped_profiles({"lord-3dm-gx5-25", "openshoe"})) v.push_back(std::move(p));
    return v;
  }();
  const std::string path = write_file("imu.csv", data, size);
  for (const auto& profile : profiles) {
    for (const bool skip : {false, true}) {
      pdrnav::ImuLogReaderOptions options;
      options.skip_bad_rows = skip;
      const ImuReplay reference = replay_imu_log(path, profile, options);
      for (const std::size_t block : {1, 2, 3, 7}) {
        options.block_size = block;
        const ImuReplay tiny = replay_imu_log(path, profile, options);
        const std::string diff = describe_difference(reference, tiny);
        require(diff.empty(), "profile '" + profile.name + "', block_size " + std::to_string(block) +
                                  (skip ? ", skip_bad_rows" : "") + ": " + diff);
      }
    }
  }
  return 0;
}
