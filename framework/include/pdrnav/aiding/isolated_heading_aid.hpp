#pragma once
// A HeadingAid whose plugin runs in a child process of its own (aiding.instances.NAME.isolation:
// process): whatever the plugin does - segfault, abort, exit(), an endless loop, printf - the
// host survives it. A thin adapter over IsolatedPluginProcess (fork, watchdog, disabling: see
// there): the child makes the real PluginHeadingAid (dlopen, ABI checks, create) itself, so
// third-party code never runs in the host process. Each call (seed, set_active, on_footfall)
// is one request with the ABI structs as they are, and one reply: the raw
// pdrnav_heading_output (validated here, in the host, by validate_plugin_output).
//
// A child that crashes, exits, hangs or garbles the protocol disables the instance: from then
// on it says nothing (kind none, status "disabled: ..."), disabled_reason() says what happened
// and where, and one warning goes to the log sink. A plugin that *reports* an error
// (PDRNAV_ERROR, a broken output contract) is still a PluginError, exactly as in-process: the
// child lives.
//
// Create failures come back as the exception the child caught (PluginError or ConfigError,
// the same message as in-process); a child that dies or hangs in create is a PluginError.
#include <cstdint>
#include <memory>
#include <string>

#include "pdrnav/aiding/heading_aid.hpp"
#include "pdrnav/aiding/isolated_plugin_process.hpp"
#include "pdrnav/aiding/plugin_heading_aid.hpp"

namespace pdrnav {

class IsolatedHeadingAid final : public IsolatedPlugin<IsolatedHeadingAid, HeadingAid, PluginHeadingAid> {
 public:
  using IsolatedPlugin::IsolatedPlugin;  // (instance_name, make, log, timeout): forks

  void seed(double fused_heading_rad, double variance_rad2) override;
  void set_active(bool active) override;
  HeadingOutput on_footfall(const Footfall& footfall, std::span<const NavigatedSample> samples,
                            double fused_heading_rad, double fused_variance_rad2, bool fused_absolute,
                            std::span<const AidReport> earlier) override;

 private:
  friend IsolatedPlugin;
  static constexpr IsolatedPluginProcess::Kind kKind{"heading aid", "the run goes on without it"};
  static std::unique_ptr<IsolatedPluginProcess::Handler> child_side(std::unique_ptr<PluginHeadingAid> aid);
  // "in seed after footfall 41": where a call between footfalls failed.
  std::string when_between_footfalls(const char* call) const;

  std::uint64_t footfalls_ = 0;  // calls made, to say "after footfall N" for seed/set_active
  std::uint64_t last_index_ = 0;
};

}  // namespace pdrnav
