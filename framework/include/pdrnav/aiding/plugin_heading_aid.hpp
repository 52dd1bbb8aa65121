#pragma once
// A HeadingAid backed by one instance of a plugin: converts Footfall and samples to the ABI
// structs, calls the plugin, validates and converts its output back. Every failure (create
// returning NULL, a call returning PDRNAV_ERROR, a non-finite or malformed output) throws
// PluginError naming the instance, with the plugin's last error message.
//
// Owns the instance and a share of its library: the instance is destroyed first, then the
// library reference dropped, so a library is never unloaded under a live instance.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pdrnav/aiding/heading_aid.hpp"
#include "pdrnav/aiding/plugin_abi_conversion.hpp"
#include "pdrnav/aiding/plugin_host_services.hpp"
#include "pdrnav/aiding/plugin_library.hpp"

namespace pdrnav {

class PluginHeadingAid final : public HeadingAid {
 public:
  // Calls the plugin's create(); throws PluginError if it fails.
  PluginHeadingAid(std::shared_ptr<const PluginLibrary> library, std::string instance_name,
                   std::unique_ptr<PluginHostServices> host);
  ~PluginHeadingAid() override;
  PluginHeadingAid(const PluginHeadingAid&) = delete;
  PluginHeadingAid& operator=(const PluginHeadingAid&) = delete;

  const std::string& instance_name() const override { return name_; }
  const std::string& type() const override { return library_->info().name; }
  void seed(double fused_heading_rad, double variance_rad2) override;
  void set_active(bool active) override;
  // Absolute headings come back wrapped to [0, 2pi), corrections to (-pi, pi].
  HeadingOutput on_footfall(const Footfall& footfall, std::span<const NavigatedSample> samples,
                            double fused_heading_rad, double fused_variance_rad2, bool fused_absolute,
                            std::span<const AidReport> earlier) override;
  // The plugin's raw output, unvalidated (an isolated instance's child sends it to the parent,
  // which validates it there); `earlier` answers its aid_output calls. Throws PluginError when
  // the call returns PDRNAV_ERROR.
  pdrnav_heading_output call_on_footfall(const pdrnav_footfall& in, const pdrnav_samples& samples,
                                         std::span<const pdrnav_aid_report> earlier);

  const PluginInfo& info() const { return library_->info(); }
  const std::shared_ptr<const PluginLibrary>& library() const { return library_; }
  const PluginHostServices& host() const { return *host_; }

 private:
  [[noreturn]] void fail(const std::string& what) const;
  void check_call(std::int32_t rc, const char* call) const;

  std::shared_ptr<const PluginLibrary> library_;  // declared first: released last
  std::unique_ptr<PluginHostServices> host_;
  std::string name_;
  pdrnav_instance* instance_ = nullptr;
  std::vector<pdrnav_imu_sample> samples_;  // reused: no allocation per footfall once grown
  AbiAidReports earlier_;
  std::uint64_t footfall_index_ = 0;
  double footfall_t_ = 0.0;
};

}  // namespace pdrnav
