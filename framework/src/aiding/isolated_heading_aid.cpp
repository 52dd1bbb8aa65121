#include "pdrnav/aiding/isolated_heading_aid.hpp"

#include "pdrnav/aiding/plugin_abi_conversion.hpp"
#include "pdrnav/aiding/plugin_output_validation.hpp"

namespace pdrnav {

namespace {

// Requests: the three calls.
enum : std::uint32_t {
  kSeed = 1,       // double heading, double variance
  kSetActive = 2,  // int32 active
  kFootfall = 3,   // a wire stride, the earlier aids' reports; reply: pdrnav_heading_output
};

// The child side: the created instance, serving the requests.
class AidInChild final : public IsolatedPluginProcess::HandlerFor<PluginHeadingAid> {
 public:
  using HandlerFor::HandlerFor;
  bool serve(std::uint32_t type, std::span<const std::byte> request, std::vector<std::byte>& reply) override {
    wire::Reader in(request);
    if (type == kSeed) {
      double v[2];
      if (!in.read(v) || !in.done()) return false;
      plugin_->seed(v[0], v[1]);
    } else if (type == kSetActive) {
      std::int32_t a = 0;
      if (!in.read(a) || !in.done()) return false;
      plugin_->set_active(a != 0);
    } else if (type == kFootfall) {
      if (!stride_.read(in) || !wire::read_aid_reports(in, earlier_) || !in.done()) return false;
      wire::append(reply, plugin_->call_on_footfall(stride_.footfall, stride_.view(), earlier_.reports));
    } else {
      return false;
    }
    return true;
  }

 private:
  AbiAidReports earlier_;  // pointing into the request
};

}  // namespace

std::unique_ptr<IsolatedPluginProcess::Handler> IsolatedHeadingAid::child_side(std::unique_ptr<PluginHeadingAid> aid) {
  return std::make_unique<AidInChild>(std::move(aid));
}

std::string IsolatedHeadingAid::when_between_footfalls(const char* what) const {
  std::string s = std::string("in ") + what;
  if (footfalls_) s += " after footfall " + std::to_string(last_index_);
  return s;
}

void IsolatedHeadingAid::seed(double fused_heading_rad, double variance_rad2) {
  const double v[2] = {fused_heading_rad, variance_rad2};
  process_.call(kSeed, v, sizeof v, when_between_footfalls("seed"));
}

void IsolatedHeadingAid::set_active(bool active) {
  const std::int32_t a = active ? 1 : 0;
  process_.call(kSetActive, &a, sizeof a, when_between_footfalls("set_active"));
}

HeadingOutput IsolatedHeadingAid::on_footfall(const Footfall& footfall, std::span<const NavigatedSample> samples,
                                              double fused_heading_rad, double fused_variance_rad2,
                                              bool fused_absolute, std::span<const AidReport> earlier) {
  if (process_.disabled()) return disabled<HeadingOutput>();
  ++footfalls_;
  last_index_ = footfall.index;
  start_request(to_abi_footfall(footfall, fused_heading_rad, fused_variance_rad2, fused_absolute), samples);
  wire::append_aid_reports(request_, earlier);
  return exchange(kFootfall, footfall_where(footfall.index, footfall.t), validate_plugin_output);
}

}  // namespace pdrnav
