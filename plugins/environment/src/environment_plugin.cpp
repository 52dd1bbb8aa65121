// The built-in context classifier "environment" (ABI 1.3): glue between the SDK and
// EnvironmentClassifier. The magnetic evidence is what the magnetometer module reports at the
// footfall (field_error_pct, dip_error_deg against the site's IGRF-14 field); the path is the
// footfall's step.
#include <cmath>
#include <string>

#include "pdrnav/environment/environment_classifier.hpp"
#include "pdrnav/sdk/context_classifier_plugin.hpp"

namespace {

namespace env = pdrnav::environment;

env::ClassifierParameters read_parameters(const pdrnav::sdk::Host& h) {
  env::ClassifierParameters p;
  auto count = [&h](const char* key, std::size_t def) {
    const double v = h.number(key, static_cast<double>(def));
    if (!(v >= 1 && v <= 10000 && v == std::floor(v)))
      throw pdrnav::sdk::ConfigProblem(std::string("params.") + key + ": must be a whole number of strides in 1..10000");
    return static_cast<std::size_t>(v);
  };
  auto positive = [&h](const char* key, double def, double max) {
    const double v = h.number(key, def);
    if (!(v > 0 && v <= max))
      throw pdrnav::sdk::ConfigProblem(std::string("params.") + key + ": must be > 0 and <= " + std::to_string(max));
    return v;
  };
  p.clean_field_pct = positive("clean_field_pct", p.clean_field_pct, 100.0);
  p.clean_dip_deg = positive("clean_dip_deg", p.clean_dip_deg, 90.0);
  p.clean_strides = count("clean_strides", p.clean_strides);
  p.clean_fraction = positive("clean_fraction", p.clean_fraction, 1.0);
  p.exit_clean_run = count("exit_clean_run", p.exit_clean_run);
  p.disturbed_strides = count("disturbed_strides", p.disturbed_strides);
  p.disturbed_fraction = positive("disturbed_fraction", p.disturbed_fraction, 1.0);
  p.straight_path_m = positive("straight_path_m", p.straight_path_m, 10000.0);
  p.straight_path_indoor_m = positive("straight_path_indoor_m", p.straight_path_indoor_m, 10000.0);
  p.max_path_turn_deg = positive("max_path_turn_deg", p.max_path_turn_deg, 180.0);
  p.min_stride_m = positive("min_stride_m", p.min_stride_m, 10.0);
  p.unknown_strides = count("unknown_strides", p.unknown_strides);
  return p;
}

class EnvironmentPlugin final : public pdrnav::sdk::ContextClassifierPlugin {
 public:
  explicit EnvironmentPlugin(const pdrnav::sdk::Host& host)
      : ContextClassifierPlugin(host),
        magnetometer_(host.text("magnetometer", "")),
        classifier_(read_parameters(host)) {}

  pdrnav::sdk::ContextProposal classify(const pdrnav_footfall& f, pdrnav::sdk::SampleRange,
                                        const pdrnav::sdk::AidReports& reports) override {
    env::StrideEvidence e;
    e.step_east_m = f.step[0] - f.rest_position_correction[0];
    e.step_north_m = f.step[1] - f.rest_position_correction[1];
    e.rest_heading_correction_rad = f.heading_increment_rad - pdrnav::sdk::motion_heading_increment(f);
    e.current_context = std::string(reports.current_context());
    // The named instance, else the first magnetometer module of the deployment.
    const auto mag = magnetometer_.empty() ? reports.find_type("magnetometer") : reports.find_instance(magnetometer_);
    // An uncalibrated magnetometer's field strength and dip say nothing about the environment.
    if (mag && !mag->has_flag(PDRNAV_FLAG_CALIBRATING)) {
      e.field_error_pct = mag->value("field_error_pct");
      e.dip_error_deg = mag->value("dip_error_deg");
    }
    // A grid-mode HDE snapping the current leg (state 3, docs/hde.md) says the building's grid
    // holds here.
    for (std::size_t i = 0; i < reports.size(); ++i) {
      const pdrnav::sdk::AidReport r = reports[i];
      const auto dominant = r.value("dominant_deg");
      if (r.active() && r.type() == "hde" && r.value("state") == 3.0 && dominant && std::isfinite(*dominant))
        e.on_building_grid = true;
    }
    const env::Proposal p = classifier_.update(e);
    pdrnav::sdk::ContextProposal out = pdrnav::sdk::ContextProposal::of(p.context, p.confidence, p.reason);
    out.values = p.values;
    host().report_status(0, p.reason);
    return out;
  }

 private:
  std::string magnetometer_;
  env::EnvironmentClassifier classifier_;
};

}  // namespace

PDRNAV_REGISTER_CONTEXT_CLASSIFIER(EnvironmentPlugin, "environment", "1.0.0", "MIT",
                                   "Outdoor / indoor / tunnel from the magnetic field against IGRF-14 and the path's "
                                   "straightness")
