#include "pdrnav/aiding/plugin_context_classifier.hpp"

#include "pdrnav/aiding/plugin_abi_conversion.hpp"
#include "pdrnav/aiding/plugin_error.hpp"
#include "pdrnav/aiding/plugin_output_validation.hpp"

namespace pdrnav {

namespace {
constexpr const char* kRole = "context classifier";
}

PluginContextClassifier::PluginContextClassifier(std::shared_ptr<const PluginLibrary> library,
                                                 std::string instance_name, std::unique_ptr<PluginHostServices> host)
    : library_(std::move(library)), host_(std::move(host)), name_(std::move(instance_name)) {
  instance_ = library_->descriptor().create(host_->table());
  if (!instance_) {
    const std::string why = !host_->config_problem().empty() ? host_->config_problem()
                            : !host_->last_error().empty()   ? host_->last_error()
                                                             : "no reason logged";
    throw PluginError(name_, "create failed (" + library_->info().path + "): " + why, "", kRole);
  }
}

PluginContextClassifier::~PluginContextClassifier() {
  if (instance_) library_->descriptor().destroy(instance_);
}

void PluginContextClassifier::fail(const std::string& what) const {
  throw PluginError(name_, "(" + library_->info().name + ") " + what, "", kRole);
}

ContextProposal PluginContextClassifier::classify(const Footfall& footfall, std::span<const NavigatedSample> samples,
                                                  std::span<const AidReport> reports,
                                                  const ClassifierContext& context) {
  const pdrnav_footfall in =
      to_abi_footfall(footfall, context.fused_heading_rad, context.fused_variance_rad2, context.fused_absolute);
  to_abi_samples(samples, samples_);
  reports_.assign(reports);
  const pdrnav_context_proposal out = call_classify(
      in, abi_samples_view(samples_), abi_aid_reports(reports_.reports, context.current.c_str(), context.automatic));
  try {
    return validate_context_proposal(out, footfall_where(footfall.index, footfall.t));
  } catch (const PluginError& e) {
    fail(e.message());
  }
}

pdrnav_context_proposal PluginContextClassifier::call_classify(const pdrnav_footfall& in, const pdrnav_samples& samples,
                                                               const pdrnav_aid_reports& reports) {
  pdrnav_context_proposal out{};
  out.struct_size = sizeof out;
  host_->set_data_time(in.t);
  host_->clear_last_error();
  if (library_->descriptor().classify(instance_, &in, &samples, &reports, &out) != PDRNAV_OK)
    fail("classify failed " + footfall_where(in.index, in.t) + ": " +
         (host_->last_error().empty() ? std::string("no reason logged") : host_->last_error()));
  return out;
}

}  // namespace pdrnav
