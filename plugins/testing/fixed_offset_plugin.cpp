// "fixed-offset": a constant heading correction of params.offset_deg with a standard
// deviation of params.sigma_deg. A test of the C++ SDK and of the fusion path end to end;
// params.heard names an instance whose "offset_deg" it reports as "heard_offset_deg" (the
// aid_output service, ABI 1.5; NaN when that instance has not spoken before this one).
#include <limits>
#include <numbers>
#include <string>

#include "pdrnav/sdk/heading_aid_plugin.hpp"

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

class FixedOffset final : public pdrnav::sdk::HeadingAidPlugin {
 public:
  explicit FixedOffset(const pdrnav::sdk::Host& host)
      : HeadingAidPlugin(host),
        offset_rad_(host.number("offset_deg", 0.0) * kDegToRad),
        sigma_rad_(host.number("sigma_deg", 1.0) * kDegToRad),
        heard_(host.text("heard", "")) {
    if (!(sigma_rad_ > 0.0)) throw pdrnav::sdk::ConfigProblem("params.sigma_deg: must be > 0");
  }

  void seed(double fused_heading_rad, double) override { seeded_ = fused_heading_rad; }
  void set_active(bool active) override { active_ = active; }

  pdrnav::sdk::HeadingOutput on_footfall(const pdrnav_footfall&, pdrnav::sdk::SampleRange samples) override {
    auto out = pdrnav::sdk::HeadingOutput::correction(offset_rad_, sigma_rad_ * sigma_rad_);
    out.status = active_ ? "active" : "shadow";
    out.with("offset_deg", offset_rad_ / kDegToRad)
        .with("samples", static_cast<double>(samples.size()))
        .with("seed_deg", seeded_ / kDegToRad);
    if (!heard_.empty()) {
      const auto other = host().aid_output(heard_.c_str());
      out.with("heard_offset_deg", other ? pdrnav::sdk::named_value(*other, "offset_deg").value_or(-1.0)
                                         : std::numeric_limits<double>::quiet_NaN());
    }
    return out;
  }

 private:
  double offset_rad_;
  double sigma_rad_;
  std::string heard_;
  double seeded_ = 0.0;
  bool active_ = false;
};

}  // namespace

PDRNAV_REGISTER_HEADING_AID(FixedOffset, "fixed-offset", "1.0.0", "MIT",
                            "Constant heading correction of params.offset_deg (testing)", "outdoor", "indoor",
                            "tunnel")
