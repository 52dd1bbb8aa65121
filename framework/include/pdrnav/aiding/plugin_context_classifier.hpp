#pragma once
// A ContextClassifier backed by one instance of a classifier plugin (ABI 1.3), in-process:
// converts the footfall, its samples and the aids' outputs to the ABI structs, calls
// classify() and validates the proposal (call_classify() is the raw call, for the child of an
// IsolatedContextClassifier). Every failure (create returning NULL, a call
// returning PDRNAV_ERROR, a malformed proposal) throws PluginError naming the instance.
#include <memory>
#include <string>
#include <vector>

#include "pdrnav/aiding/context_classifier.hpp"
#include "pdrnav/aiding/plugin_abi_conversion.hpp"
#include "pdrnav/aiding/plugin_host_services.hpp"
#include "pdrnav/aiding/plugin_library.hpp"

namespace pdrnav {

class PluginContextClassifier final : public ContextClassifier {
 public:
  PluginContextClassifier(std::shared_ptr<const PluginLibrary> library, std::string instance_name,
                          std::unique_ptr<PluginHostServices> host);
  ~PluginContextClassifier() override;
  PluginContextClassifier(const PluginContextClassifier&) = delete;
  PluginContextClassifier& operator=(const PluginContextClassifier&) = delete;

  const std::string& instance_name() const override { return name_; }
  const std::string& type() const override { return library_->info().name; }
  ContextProposal classify(const Footfall& footfall, std::span<const NavigatedSample> samples,
                           std::span<const AidReport> reports, const ClassifierContext& context) override;
  // The plugin's raw proposal, unvalidated (an isolated classifier's child sends it to the
  // parent, which validates it there). Throws PluginError when classify returns PDRNAV_ERROR.
  pdrnav_context_proposal call_classify(const pdrnav_footfall& in, const pdrnav_samples& samples,
                                        const pdrnav_aid_reports& reports);
  const PluginHostServices& host() const { return *host_; }

 private:
  [[noreturn]] void fail(const std::string& what) const;

  std::shared_ptr<const PluginLibrary> library_;  // declared first: released last
  std::unique_ptr<PluginHostServices> host_;
  std::string name_;
  pdrnav_instance* instance_ = nullptr;
  // Reused between footfalls: no allocation per footfall once grown.
  std::vector<pdrnav_imu_sample> samples_;
  AbiAidReports reports_;  // reused: no allocation per footfall once grown
};

}  // namespace pdrnav
