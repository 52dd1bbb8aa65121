#include "pdrnav/aiding/isolated_context_classifier.hpp"

#include "pdrnav/aiding/plugin_abi_conversion.hpp"
#include "pdrnav/aiding/plugin_output_validation.hpp"

namespace pdrnav {

namespace {

// The one request: a wire stride, int32 automatic, text current context, the aid reports
// (wire::append_aid_reports). Reply: pdrnav_context_proposal.
constexpr std::uint32_t kClassify = 1;

// The child side: the created classifier, and the request rebuilt as ABI structs.
class ClassifierInChild final : public IsolatedPluginProcess::HandlerFor<PluginContextClassifier> {
 public:
  using HandlerFor::HandlerFor;
  bool serve(std::uint32_t type, std::span<const std::byte> request, std::vector<std::byte>& reply) override {
    wire::Reader in(request);
    std::int32_t automatic = 0;
    const char* current = nullptr;
    if (type != kClassify || !stride_.read(in) || !in.read(automatic) || !(current = in.text()) ||
        !wire::read_aid_reports(in, reports_) || !in.done())
      return false;
    wire::append(reply, plugin_->call_classify(stride_.footfall, stride_.view(),
                                               abi_aid_reports(reports_.reports, current, automatic != 0)));
    return true;
  }

 private:
  AbiAidReports reports_;  // pointing into the request
};

}  // namespace

std::unique_ptr<IsolatedPluginProcess::Handler> IsolatedContextClassifier::child_side(
    std::unique_ptr<PluginContextClassifier> classifier) {
  return std::make_unique<ClassifierInChild>(std::move(classifier));
}

ContextProposal IsolatedContextClassifier::classify(const Footfall& footfall, std::span<const NavigatedSample> samples,
                                                    std::span<const AidReport> reports,
                                                    const ClassifierContext& context) {
  if (process_.disabled()) return disabled<ContextProposal>();
  start_request(
      to_abi_footfall(footfall, context.fused_heading_rad, context.fused_variance_rad2, context.fused_absolute),
      samples);
  wire::append(request_, std::int32_t{context.automatic ? 1 : 0});
  wire::append_text(request_, context.current);
  wire::append_aid_reports(request_, reports);
  return exchange(kClassify, footfall_where(footfall.index, footfall.t), validate_context_proposal);
}

}  // namespace pdrnav
