#pragma once
// Footfalls and navigated samples as the plugin ABI's C structs (sdk/plugin_abi.h). Shared by
// the in-process plugin wrapper and the isolated one, which sends these structs to its child.
#include <span>
#include <string>
#include <vector>

#include "pdrnav/core/footfall.hpp"
#include "pdrnav/core/navigated_sample.hpp"
#include "pdrnav/sdk/plugin_abi.h"

namespace pdrnav {

pdrnav_footfall to_abi_footfall(const Footfall& f, double fused_heading_rad, double fused_variance_rad2,
                                bool fused_absolute);
// Fills `out` (resized; reuse it to avoid an allocation per footfall).
void to_abi_samples(std::span<const NavigatedSample> samples, std::vector<pdrnav_imu_sample>& out);
// "at footfall 3 (t = 12.5 s)": how host messages say when.
std::string footfall_where(std::uint64_t index, double t);

}  // namespace pdrnav
