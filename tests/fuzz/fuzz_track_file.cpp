// read_track_csv: the track `pdrnav run` writes, read back for `pdrnav evaluate`. Oracles: no
// crash or undocumented exception; rows are finite with increasing time.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fuzz_common.hpp"
#include "pdrnav/eval/track_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pdrnav_fuzz;
  const std::string path = write_file("track.csv", data, size);
  expect_documented([&] {
    const auto track = pdrnav::eval::read_track_csv(path);
    for (std::size_t i = 0; i < track.size(); ++i) {
      const auto& r = track[i];
      require(std::isfinite(r.t) && std::isfinite(r.x) && std::isfinite(r.y) && std::isfinite(r.z) &&
                  std::isfinite(r.heading_deg),
              "read_track_csv: non-finite value");
      require(i == 0 || r.t > track[i - 1].t, "read_track_csv: time does not increase");
      require(!r.geodetic || (r.lat_deg >= -90 && r.lat_deg <= 90 && r.lon_deg >= -180 && r.lon_deg <= 180 &&
                              std::isfinite(r.alt_m)),
              "read_track_csv: geodetic position out of range");
      require(r.geodetic == track[0].geodetic, "read_track_csv: geodetic columns on some rows only");
    }
  });
  return 0;
}
