#include "pdrnav/aiding/plugin_heading_aid.hpp"

#include <sstream>

#include "pdrnav/aiding/plugin_abi_conversion.hpp"
#include "pdrnav/aiding/plugin_error.hpp"
#include "pdrnav/aiding/plugin_output_validation.hpp"

namespace pdrnav {

namespace {

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

PluginHeadingAid::PluginHeadingAid(std::shared_ptr<const PluginLibrary> library, std::string instance_name,
                                   std::unique_ptr<PluginHostServices> host)
    : library_(std::move(library)), host_(std::move(host)), name_(std::move(instance_name)) {
  instance_ = library_->descriptor().create(host_->table());
  if (!instance_) {
    // A wrong-typed parameter is the likeliest cause; its FILE:LINE beats the plugin's words.
    const std::string why = !host_->config_problem().empty() ? host_->config_problem()
                            : !host_->last_error().empty()   ? host_->last_error()
                                                             : "no reason logged";
    throw PluginError(name_, "create failed (" + library_->info().path + "): " + why);
  }
}

PluginHeadingAid::~PluginHeadingAid() {
  if (instance_) library_->descriptor().destroy(instance_);
}

void PluginHeadingAid::fail(const std::string& what) const {
  throw PluginError(name_, "(" + library_->info().name + ") " + what);
}

void PluginHeadingAid::check_call(std::int32_t rc, const char* call) const {
  if (rc == PDRNAV_OK) return;
  std::string what = std::string(call) + " failed";
  if (footfall_index_ || footfall_t_ != 0.0)
    what += " at footfall " + std::to_string(footfall_index_) + " (t = " + number_text(footfall_t_) + " s)";
  what += ": " + (host_->last_error().empty() ? std::string("no reason logged") : host_->last_error());
  fail(what);
}

void PluginHeadingAid::seed(double fused_heading_rad, double variance_rad2) {
  const auto& d = library_->descriptor();
  if (!d.seed) return;
  host_->clear_last_error();
  check_call(d.seed(instance_, fused_heading_rad, variance_rad2), "seed");
}

void PluginHeadingAid::set_active(bool active) {
  const auto& d = library_->descriptor();
  if (!d.set_active) return;
  host_->clear_last_error();
  check_call(d.set_active(instance_, active ? 1 : 0), "set_active");
}

HeadingOutput PluginHeadingAid::on_footfall(const Footfall& footfall, std::span<const NavigatedSample> samples,
                                            double fused_heading_rad, double fused_variance_rad2,
                                            bool fused_absolute, std::span<const AidReport> earlier) {
  const pdrnav_footfall in = to_abi_footfall(footfall, fused_heading_rad, fused_variance_rad2, fused_absolute);
  to_abi_samples(samples, samples_);
  earlier_.assign(earlier);
  const pdrnav_heading_output out = call_on_footfall(in, abi_samples_view(samples_), earlier_.reports);
  try {
    return validate_plugin_output(out, footfall_where(footfall.index, footfall.t));
  } catch (const PluginError& e) {
    fail(e.message());
  }
}

pdrnav_heading_output PluginHeadingAid::call_on_footfall(const pdrnav_footfall& in, const pdrnav_samples& samples,
                                                         std::span<const pdrnav_aid_report> earlier) {
  footfall_index_ = in.index;
  footfall_t_ = in.t;
  pdrnav_heading_output out{};
  out.struct_size = sizeof out;
  host_->set_data_time(in.t);
  host_->clear_last_error();
  host_->set_earlier_reports(earlier);
  const std::int32_t rc = library_->descriptor().on_footfall(instance_, &in, &samples, &out);
  host_->set_earlier_reports({});
  check_call(rc, "on_footfall");
  return out;
}

}  // namespace pdrnav
