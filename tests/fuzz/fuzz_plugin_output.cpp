// validate_plugin_output: the host's check of what a heading-aid plugin wrote into
// pdrnav_heading_output, a struct the host cannot trust (a buggy or hostile plugin may
// leave any bytes there: no NUL in status or in a value name, value_count beyond
// PDRNAV_MAX_VALUES, a NaN variance, a struct_size of its own). The input bytes are the
// struct as the plugin left it (short inputs leave the rest as the host zeroed it), with
// struct_size as the host set it unless the input is long enough to overwrite it too.
// Oracles: no crash or undocumented exception (PluginError only); an accepted output keeps
// the header's promises: finite heading in its documented range, a variance whose sigma is
// within the plausibility bounds, at most value_count values, no control characters.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz_common.hpp"
#include "pdrnav/aiding/plugin_output_validation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pdrnav_fuzz;
  pdrnav_heading_output out;
  std::memset(&out, 0, sizeof out);
  out.struct_size = sizeof out;
  // The first 4 bytes would be struct_size: keep the host's value unless there is a whole
  // struct's worth of input, so most inputs test the fields a plugin writes.
  if (size >= sizeof out) {
    std::memcpy(&out, data, sizeof out);
  } else if (size > 0) {
    std::memcpy(reinterpret_cast<unsigned char*>(&out) + sizeof out.struct_size, data,
                std::min(size, sizeof out - sizeof out.struct_size));
  }
  pdrnav::HeadingOutput h;
  const std::string error = expect_documented([&] { h = pdrnav::validate_plugin_output(out, "fuzz"); });
  if (!error.empty()) return 0;
  constexpr double kPi = 3.14159265358979323846;
  if (h.kind != pdrnav::HeadingOutput::Kind::none) {
    require(std::isfinite(h.heading_rad), "accepted a non-finite heading");
    require(std::isfinite(h.variance_rad2) && h.variance_rad2 > 0, "accepted a variance that is not finite and > 0");
    const double sigma = std::sqrt(h.variance_rad2);
    require(sigma <= pdrnav::kMaxPluginHeadingSigmaRad && sigma >= pdrnav::kMinPluginHeadingSigmaRad,
            "accepted an implausible sigma");
    if (h.kind == pdrnav::HeadingOutput::Kind::absolute_heading)
      require(h.heading_rad >= 0 && h.heading_rad < 2 * kPi, "absolute heading outside [0, 2pi)");
    else
      require(h.heading_rad > -kPi && h.heading_rad <= kPi, "correction outside (-pi, pi]");
  }
  require(h.values.size() <= PDRNAV_MAX_VALUES && h.values.size() <= out.value_count, "more values than given");
  const auto one_line = [](const std::string& s) {
    for (const char c : s)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return false;
    return true;
  };
  require(one_line(h.status), "status has a control character");
  for (const auto& [name, value] : h.values) {
    require(name.size() <= PDRNAV_VALUE_NAME_SIZE, "value name longer than its buffer");
    require(one_line(name), "value name has a control character");
  }
  return 0;
}
