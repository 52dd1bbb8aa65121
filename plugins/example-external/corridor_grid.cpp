// corridor-grid: heuristic drift elimination for buildings. Corridors run along a few
// dominant directions (every 90 deg from params.grid_deg); while the walker goes straight
// and the fused heading is within params.tolerance_deg of one of them, report that
// direction as an absolute heading with params.sigma_deg.
#include <cmath>
#include <numbers>

#include "pdrnav/sdk/heading_aid_plugin.hpp"

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

class CorridorGrid final : public pdrnav::sdk::HeadingAidPlugin {
 public:
  explicit CorridorGrid(const pdrnav::sdk::Host& host)
      : HeadingAidPlugin(host),
        grid_(host.number("grid_deg", 0.0) * kDeg),
        tolerance_(host.number("tolerance_deg", 15.0) * kDeg),
        max_turn_rate_(host.number("max_turn_rate_deg_s", 10.0) * kDeg),
        sigma_(host.number("sigma_deg", 3.0) * kDeg) {
    if (!(sigma_ > 0.0)) throw pdrnav::sdk::ConfigProblem("params.sigma_deg: must be > 0");
  }

  pdrnav::sdk::HeadingOutput on_footfall(const pdrnav_footfall& f, pdrnav::sdk::SampleRange) override {
    using pdrnav::sdk::HeadingOutput;
    if (std::abs(f.turn_rate_rad_s) > max_turn_rate_) return HeadingOutput::none(0, "turning");
    // Nearest grid direction to the fused heading, and how far off it is.
    const double quarter = std::numbers::pi / 2.0;
    const double k = std::round((f.fused_heading_rad - grid_) / quarter);
    const double target = grid_ + k * quarter;
    const double off = std::remainder(f.fused_heading_rad - target, 2.0 * std::numbers::pi);
    if (std::abs(off) > tolerance_) return HeadingOutput::none(0, "off grid");
    auto out = HeadingOutput::absolute(target, sigma_ * sigma_);
    out.status = "on grid";
    out.with("offset_deg", off / kDeg);
    return out;
  }

 private:
  double grid_, tolerance_, max_turn_rate_, sigma_;
};

}  // namespace

PDRNAV_REGISTER_HEADING_AID(CorridorGrid, "corridor-grid", "0.1.0", "MIT",
                            "Snaps straight walks to the building's corridor grid (example)", "indoor")
