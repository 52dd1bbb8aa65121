#pragma once
// Header-only C++ convenience for a context classifier (ABI 1.3): derive from
// ContextClassifierPlugin, register with PDRNAV_REGISTER_CONTEXT_CLASSIFIER. At every footfall,
// after every heading aid has spoken, classify() sees the footfall, the stride's samples and
// what each aid said, and proposes the environment context the walker is in (or nothing).
// The host decides what to do with it (confidence floor, hysteresis, dwell, an operator's
// override: docs/contexts.md). Exceptions never cross the boundary.
//
//   class AlwaysIndoor : public pdrnav::sdk::ContextClassifierPlugin {
//    public:
//     using ContextClassifierPlugin::ContextClassifierPlugin;
//     pdrnav::sdk::ContextProposal classify(const pdrnav_footfall&, pdrnav::sdk::SampleRange,
//                                           const pdrnav::sdk::AidReports&) override {
//       return pdrnav::sdk::ContextProposal::of("indoor", 1.0, "always indoors");
//     }
//   };
//   PDRNAV_REGISTER_CONTEXT_CLASSIFIER(AlwaysIndoor, "always-indoor", "1.0.0", "MIT", "Says indoor")
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "pdrnav/sdk/plugin_support.hpp"

namespace pdrnav::sdk {

// What classify returns; converted into pdrnav_context_proposal at the boundary (texts are
// truncated to the ABI's fixed sizes).
struct ContextProposal {
  std::string context;  // empty: no opinion
  double confidence = 0.0;
  std::string status;
  std::vector<std::pair<std::string, double>> values;

  static ContextProposal none(std::string status = {}) {
    ContextProposal p;
    p.status = std::move(status);
    return p;
  }
  static ContextProposal of(std::string context, double confidence, std::string status = {}) {
    ContextProposal p;
    p.context = std::move(context);
    p.confidence = confidence;
    p.status = std::move(status);
    return p;
  }
  ContextProposal& with(std::string name, double value) {
    values.emplace_back(std::move(name), value);
    return *this;
  }
};

// One heading aid's report at this footfall.
class AidReport {
 public:
  explicit AidReport(const pdrnav_aid_report& r) : r_(r) {}
  std::string_view instance() const { return r_.instance_name ? r_.instance_name : ""; }
  std::string_view type() const { return r_.type ? r_.type : ""; }
  bool active() const { return r_.active != 0; }
  const pdrnav_heading_output& output() const { return *r_.output; }
  bool spoke() const { return r_.output->kind != PDRNAV_OUTPUT_NONE; }
  bool has_flag(std::uint32_t flag) const { return (r_.output->flags & flag) != 0; }
  // A named value of the output; nullopt when absent or NaN ("not available").
  std::optional<double> value(std::string_view name) const { return named_value(*r_.output, name); }

 private:
  const pdrnav_aid_report& r_;
};

// Every aid's report, honouring the host's stride, with the host's current context.
class AidReports {
 public:
  explicit AidReports(const pdrnav_aid_reports* r) : r_(r) {}
  std::size_t size() const { return r_ && r_->data ? static_cast<std::size_t>(r_->count) : 0; }
  AidReport operator[](std::size_t i) const {
    return AidReport(*reinterpret_cast<const pdrnav_aid_report*>(reinterpret_cast<const unsigned char*>(r_->data) +
                                                                  i * r_->report_size));
  }
  // The first report from an instance of this plugin type (e.g. "magnetometer").
  std::optional<AidReport> find_type(std::string_view type) const {
    for (std::size_t i = 0; i < size(); ++i)
      if ((*this)[i].type() == type) return (*this)[i];
    return std::nullopt;
  }
  std::optional<AidReport> find_instance(std::string_view name) const {
    for (std::size_t i = 0; i < size(); ++i)
      if ((*this)[i].instance() == name) return (*this)[i];
    return std::nullopt;
  }
  std::string_view current_context() const { return r_ && r_->current_context ? r_->current_context : ""; }
  // False while an operator's command overrides the classifier (its proposals are then only
  // logged).
  bool automatic() const { return r_ && r_->automatic != 0; }

 private:
  const pdrnav_aid_reports* r_;
};

// Base class of a C++ classifier: a constructor taking const Host& that reads every parameter
// (unread params keys are rejected once create returns). Calls come one at a time.
class ContextClassifierPlugin {
 public:
  explicit ContextClassifierPlugin(const Host& host) : host_(host) {}
  virtual ~ContextClassifierPlugin() = default;
  ContextClassifierPlugin(const ContextClassifierPlugin&) = delete;
  ContextClassifierPlugin& operator=(const ContextClassifierPlugin&) = delete;

  // Every footfall, after every heading aid. footfall, samples and reports are valid only
  // during the call.
  virtual ContextProposal classify(const pdrnav_footfall& footfall, SampleRange samples, const AidReports& reports) = 0;

  const Host& host() const { return host_; }

 private:
  Host host_;
};

namespace detail {

inline void to_abi(const ContextProposal& in, pdrnav_context_proposal* out) {
  copy_text(out->context, sizeof out->context, in.context);
  out->confidence = in.confidence;
  copy_text(out->status, sizeof out->status, in.status);
  out->value_count = copy_values(in.values, out->values);
}

template <class Plugin>
struct ClassifierTrampolines : InstanceCalls<ContextClassifierPlugin, Plugin> {
  using InstanceCalls<ContextClassifierPlugin, Plugin>::guarded;
  static std::int32_t classify(pdrnav_instance* instance, const pdrnav_footfall* footfall,
                               const pdrnav_samples* samples, const pdrnav_aid_reports* reports,
                               pdrnav_context_proposal* proposal) noexcept {
    return guarded(instance, "classify", [&](ContextClassifierPlugin& p) {
      to_abi(p.classify(*footfall, SampleRange(samples), AidReports(reports)), proposal);
    });
  }
};

template <class Plugin>
constexpr pdrnav_plugin_descriptor make_classifier_descriptor(const char* name, const char* version,
                                                              const char* license, const char* description) {
  pdrnav_plugin_descriptor d{};
  d.struct_size = sizeof(pdrnav_plugin_descriptor);
  d.abi_major = PDRNAV_ABI_MAJOR;
  d.abi_minor = PDRNAV_ABI_MINOR;
  d.name = name;
  d.version = version;
  d.license = license;
  d.description = description;
  d.create = &ClassifierTrampolines<Plugin>::create;
  d.destroy = &ClassifierTrampolines<Plugin>::destroy;
  d.kind = PDRNAV_KIND_CONTEXT_CLASSIFIER;
  d.classify = &ClassifierTrampolines<Plugin>::classify;
  return d;
}

}  // namespace detail
}  // namespace pdrnav::sdk

// Defines the library's entry point. Use once per library, at namespace scope.
#define PDRNAV_REGISTER_CONTEXT_CLASSIFIER(Class, name, version, license, description)                   \
  static_assert(std::is_base_of_v<::pdrnav::sdk::ContextClassifierPlugin, Class>,                        \
                #Class " must derive from pdrnav::sdk::ContextClassifierPlugin");                        \
  extern "C" PDRNAV_PLUGIN_EXPORT const pdrnav_plugin_descriptor* pdrnav_plugin_entry(void) {             \
    static const pdrnav_plugin_descriptor descriptor =                                                    \
        ::pdrnav::sdk::detail::make_classifier_descriptor<Class>(name, version, license, description);   \
    return &descriptor;                                                                                   \
  }
