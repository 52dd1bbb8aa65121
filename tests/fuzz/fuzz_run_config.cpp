// load_run_config on arbitrary YAML (the deployment configuration: input, pdr.*, site,
// aiding, contexts). Oracle: no crash or undocumented exception (ConfigError only).
#include <cstddef>
#include <cstdint>

#include "fuzz_common.hpp"
#include "pdrnav/config/run_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pdrnav_fuzz;
  const std::string path = write_file("run.yaml", data, size);
  expect_documented([&] { (void)pdrnav::load_run_config(path); });
  return 0;
}
