// The PDR core's timing path on a hostile clock: a synthetic gait (tests/common/
// synthetic_gait.hpp) pushed through PdrCore while the input bytes drop samples (gaps of any
// length, bridged or not), jitter and repeat timestamps, step the clock back and insert rows
// of extreme but finite values. Byte 0 picks the rate (40-2080 Hz), byte 1 the stride period
// (0.6-2.1 s); then 4-byte events until the input ends. Oracles: only SampleTimeError is
// thrown; footfall times never go back and positions stay finite; the gap counts agree
// (bridged <= gaps, bridged footfalls <= footfalls, bridged time finite and >= 0).
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fuzz_common.hpp"
#include "pdrnav/core/pdr_core.hpp"
#include "synthetic_gait.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pdrnav_fuzz;
  if (size < 2) return 0;
  const double rate = 40.0 + 8.0 * data[0];
  const double period = 0.6 + data[1] / 170.0;
  const double dt = 1.0 / rate;
  pdrnav::PdrCore core;
  double t = 0.0, last_footfall = -1e300;
  std::uint64_t pushed = 0;
  constexpr std::uint64_t kMaxSamples = 60000;
  auto check = [&](bool closed) {
    if (!closed) return;
    const pdrnav::Footfall& f = core.footfall();
    require(f.t >= last_footfall, "footfall times went back");
    require(f.position.allFinite(), "footfall position not finite");
    last_footfall = f.t;
  };
  auto push = [&](pdrnav::ImuSample s) {
    ++pushed;
    check(core.push(s));
  };
  try {
    // Two seconds of steady gait first, so the core aligns and learns a stride period.
    for (; t < 2.0 + 2 * period; t += dt) push(pdrnav::testing::synthetic_gait(t, period));
    for (std::size_t i = 2; i + 4 <= size && pushed < kMaxSamples; i += 4) {
      const std::uint8_t kind = data[i] % 6, a = data[i + 1], b = data[i + 2], c = data[i + 3];
      switch (kind) {
        case 0:  // walk on
          for (int k = 0; k < 4 * a + 1 && pushed < kMaxSamples; ++k, t += dt)
            push(pdrnav::testing::synthetic_gait(t, period));
          break;
        case 1:  // a gap of up to 65 s
          t += (a * 256 + b) / 1000.0;
          break;
        case 2:  // one jittered step
          t += dt * (b - 128) / 64.0;
          push(pdrnav::testing::synthetic_gait(t, period));
          break;
        case 3:  // the clock steps back
          t -= a * 0.1;
          push(pdrnav::testing::synthetic_gait(t, period));
          break;
        case 4:  // a repeated timestamp with new data
          push(pdrnav::testing::synthetic_gait(t + dt * 0.5, period));
          push(pdrnav::testing::synthetic_gait(t + dt * 0.5, period));
          break;
        default: {  // a row of extreme values (finite: the reader refuses the others)
          pdrnav::ImuSample s = pdrnav::testing::synthetic_gait(t, period);
          s.gyro.x() = (a - 128) * 10.0;
          s.accel.y() = (b - 128) * 50.0;
          s.gyro.z() = c % 2 ? 1e6 : -1e-6;
          push(s);
          t += dt;
        }
      }
    }
    check(core.finish());
  } catch (const pdrnav::SampleTimeError&) {
    return 0;  // documented: a clock the core cannot navigate on
  } catch (const std::exception& e) {
    finding(std::string("undocumented exception: ") + e.what());
  }
  const pdrnav::PdrStats st = core.stats();
  require(st.gaps_bridged <= st.timing.gaps, "more gaps bridged than gaps");
  require(st.bridged_footfalls <= st.footfalls, "more bridged footfalls than footfalls");
  require(std::isfinite(st.bridged_s) && st.bridged_s >= 0, "bridged time not finite or negative");
  return 0;
}
