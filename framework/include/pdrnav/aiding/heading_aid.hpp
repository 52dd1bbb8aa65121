#pragma once
// The host-side view of one heading-aiding instance (a loaded plugin's instance, or a
// built-in). The plugin ABI (sdk/include/pdrnav/sdk/plugin_abi.h) is wrapped behind this so
// the context manager and the fusion never touch C structs or dlopen handles.
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "pdrnav/core/footfall.hpp"
#include "pdrnav/core/navigated_sample.hpp"

namespace pdrnav {

// What an aid says at a footfall.
struct HeadingOutput {
  enum class Kind { none, absolute_heading, heading_correction };
  Kind kind = Kind::none;
  // absolute_heading: compass heading (rad, clockwise from north) with its variance.
  // heading_correction: the correction to add to the PDR heading (rad, clockwise), with the
  // variance of the corrected heading.
  double heading_rad = 0.0;
  double variance_rad2 = 0.0;
  std::uint32_t flags = 0;               // PDRNAV_FLAG_* from the ABI
  std::string status;                    // one line for people
  std::vector<std::pair<std::string, double>> values;  // named diagnostics to log/publish
  // Why the host refused a heading the plugin gave (an implausible variance: see
  // plugin_output_validation.hpp); kind is then none. Empty when nothing was refused.
  std::string refused;
};

// What one heading aid said at this footfall (pointers into the fusion's state, valid for the
// call): what a classifier sees of every aid, and an aid of the aids listed before it.
struct AidReport {
  const std::string* instance = nullptr;
  const std::string* type = nullptr;
  bool active = false;
  const HeadingOutput* output = nullptr;
};

class HeadingAid {
 public:
  virtual ~HeadingAid() = default;
  virtual const std::string& instance_name() const = 0;
  virtual const std::string& type() const = 0;
  // Handover: the fused heading and its variance at the moment this aid becomes active.
  virtual void seed(double fused_heading_rad, double variance_rad2) = 0;
  virtual void set_active(bool active) = 0;
  // Called at every footfall for every instance (inactive ones run in shadow mode).
  // `samples` are the samples since the previous footfall, as the core navigated them. `fused_heading_rad` is the
  // host's current fused heading before this footfall's output is applied; fused_absolute
  // says whether an absolute heading has ever set it (else it is relative to the
  // conventional initial heading, whatever its variance). `earlier` are the outputs of the
  // instances configured before this one, at this footfall (the aid_output service, ABI 1.5).
  virtual HeadingOutput on_footfall(const Footfall& footfall, std::span<const NavigatedSample> samples,
                                    double fused_heading_rad, double fused_variance_rad2, bool fused_absolute,
                                    std::span<const AidReport> earlier) = 0;
  // Why the instance was taken out of the run (an isolated plugin that crashed, exited or
  // hung: "crashed (Segmentation fault) at footfall 41 (t = 52.3 s)"); empty while it works.
  // A disabled instance says nothing (kind none) for the rest of the run.
  virtual std::string disabled_reason() const { return {}; }
};

}  // namespace pdrnav
