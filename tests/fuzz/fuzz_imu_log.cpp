// ImuLogReader on the canonical CSV (t,gx,gy,gz,ax,ay,az[,mx,my,mz]), plain or gzip (the
// reader recognises gzip by its magic bytes), strict and with skip_bad_rows.
// Oracles: no crash or undocumented exception; every value returned is finite; a strict read
// that succeeds reads the same rows as a lenient one, which skips nothing.
// The strict read uses the default 1 MiB block (the production path), the lenient one 4 KiB:
// under ASan the big buffer costs ~4 ms of page faults per reader, 30x the parse.
#include <cstddef>
#include <cstdint>

#include "imu_replay.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pdrnav_fuzz;
  const std::string path = write_file("imu.csv", data, size);
  static const pdrnav::SensorProfile canonical = pdrnav::SensorProfile::canonical();

  pdrnav::ImuLogReaderOptions strict;
  const ImuReplay a = replay_imu_log(path, canonical, strict);
  check_canonical_samples(a);

  pdrnav::ImuLogReaderOptions lenient;
  lenient.skip_bad_rows = true;
  lenient.block_size = 4096;
  const ImuReplay b = replay_imu_log(path, canonical, lenient);
  check_canonical_samples(b);
  require(b.rows_skipped == 0 || !b.first_skip_reason.empty(), "rows skipped without a reason");
  if (a.error.empty() && a.lines.size() < 100000) {
    require(b.error.empty(), "strict read succeeded but the lenient one failed: " + b.error);
    require(b.rows_skipped == 0, "strict read succeeded but the lenient one skipped rows");
    require(a.lines == b.lines && same_values(a.values, b.values), "strict and lenient reads differ");
  }
  return 0;
}
