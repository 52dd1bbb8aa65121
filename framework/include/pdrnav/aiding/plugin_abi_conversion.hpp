#pragma once
// Footfalls and navigated samples as the plugin ABI's C structs (sdk/plugin_abi.h). Shared by
// the in-process plugin wrapper and the isolated one, which sends these structs to its child.
#include <span>
#include <string>
#include <vector>

#include "pdrnav/aiding/heading_aid.hpp"
#include "pdrnav/core/footfall.hpp"
#include "pdrnav/core/navigated_sample.hpp"
#include "pdrnav/sdk/plugin_abi.h"

namespace pdrnav {

pdrnav_footfall to_abi_footfall(const Footfall& f, double fused_heading_rad, double fused_variance_rad2,
                                bool fused_absolute);
// Fills `out` (resized; reuse it to avoid an allocation per footfall).
void to_abi_samples(std::span<const NavigatedSample> samples, std::vector<pdrnav_imu_sample>& out);
// The ABI's view of converted samples (valid while `samples` is unchanged).
pdrnav_samples abi_samples_view(const std::vector<pdrnav_imu_sample>& samples);
// A classifier's pdrnav_aid_reports over `reports` (valid while they and the strings are).
pdrnav_aid_report abi_aid_report(bool active, const char* instance_name, const char* type,
                                 const pdrnav_heading_output* output);
pdrnav_aid_reports abi_aid_reports(const std::vector<pdrnav_aid_report>& reports, const char* current_context,
                                   bool automatic);
// AidReports as ABI structs, with the outputs they point to (reused from call to call).
struct AbiAidReports {
  std::vector<pdrnav_heading_output> outputs;
  std::vector<pdrnav_aid_report> reports;  // pointing into outputs and the AidReports' strings
  void assign(std::span<const AidReport> from);
};
// A heading aid's output as the host took it, back into the ABI struct (for a classifier's
// pdrnav_aid_report): texts cut to the ABI's sizes, values beyond PDRNAV_MAX_VALUES dropped.
pdrnav_heading_output to_abi_output(const HeadingOutput& output);
// "at footfall 3 (t = 12.5 s)": how host messages say when.
std::string footfall_where(std::uint64_t index, double t);

}  // namespace pdrnav
