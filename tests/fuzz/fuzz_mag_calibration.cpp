// The magnetometer calibration file: load_calibration on arbitrary bytes. It is noexcept and
// reports missing/corrupt/foreign files by status, so any exception is a finding (it would
// terminate). Oracles: a message exactly when not ok; a value exactly when ok; a file that
// loads saves and loads back to the same canonical payload (the checksum's view).
#include <cstddef>
#include <cstdint>

#include "fuzz_common.hpp"
#include "pdrnav/magnetometer/calibration_store.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pdrnav_fuzz;
  namespace mag = pdrnav::magnetometer;
  const std::string path = write_file("calibration.yaml", data, size);
  const mag::LoadResult r = mag::load_calibration(path);
  require(r.ok() == r.value.has_value(), "value set iff ok");
  require(r.ok() == r.message.empty(), "message empty iff ok");
  if (!r.ok()) return 0;

  const std::string again = scratch_dir() + "/resaved.yaml";
  const std::string error = expect_documented([&] { mag::save_calibration(again, *r.value); }, Plain::allowed);
  require(error.empty(), "a calibration that loaded does not save: " + error);
  const mag::LoadResult back = mag::load_calibration(again);
  require(back.ok(), "a calibration that loaded and saved does not load back: " + back.message);
  require(mag::canonical_payload(*back.value) == mag::canonical_payload(*r.value), "save/load round trip changed the payload");
  return 0;
}
