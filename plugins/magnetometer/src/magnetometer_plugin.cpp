// The "magnetometer" heading-aiding plugin: the ABI glue around MagnetometerHeadingModule.
// Reads the instance's params (config/reference.yaml documents each), takes the site's
// IGRF field from the host, and turns footfalls into absolute true headings.
#include <cmath>
#include <numbers>
#include <optional>

#include "pdrnav/magnetometer/magnetometer_heading_module.hpp"
#include "pdrnav/sdk/heading_aid_plugin.hpp"

namespace {

namespace mag = pdrnav::magnetometer;
using pdrnav::sdk::ConfigProblem;
using pdrnav::sdk::Host;
constexpr double kDeg = std::numbers::pi / 180.0;

// A number param that must lie in [lo, hi]; the host's FILE:LINE covers wrong types only.
double bounded(const Host& h, const char* key, double def, double lo, double hi) {
  const double v = h.number(key, def);
  if (!(v >= lo && v <= hi))
    throw ConfigProblem(std::string("params.") + key + ": " + std::to_string(v) + " is outside [" + std::to_string(lo) +
                        ", " + std::to_string(hi) + "]");
  return v;
}

std::size_t count(const Host& h, const char* key, std::size_t def, double lo, double hi) {
  const double v = bounded(h, key, static_cast<double>(def), lo, hi);
  if (v != std::floor(v)) throw ConfigProblem(std::string("params.") + key + ": expected a whole number");
  return static_cast<std::size_t>(v);
}

mag::ModuleParams read_params(const Host& h) {
  mag::ModuleParams p;
  p.calibration_file = h.path("calibration_file", "");
  p.background_calibration = h.boolean("background_calibration", p.background_calibration);
  p.scale_to_reference = h.boolean("scale_to_reference", p.scale_to_reference);
  p.aid_uncalibrated = h.boolean("aid_uncalibrated", p.aid_uncalibrated);
  p.levelling.enabled = h.boolean("levelling_offset", p.levelling.enabled);
  const double declination = h.number("declination_deg", std::numeric_limits<double>::quiet_NaN());
  if (!std::isnan(declination)) p.declination_rad = bounded(h, "declination_deg", 0.0, -180.0, 180.0) * kDeg;

  auto& g = p.gates;
  g.min_points = count(h, "calibration.min_points", g.min_points, 5, 100000);
  g.max_azimuth_gap_deg = bounded(h, "calibration.max_azimuth_gap_deg", g.max_azimuth_gap_deg, 1.0, 180.0);
  g.max_residual_rms_uT = bounded(h, "calibration.max_residual_rms_uT", g.max_residual_rms_uT, 0.01, 100.0);
  g.max_outlier_fraction = bounded(h, "calibration.max_outlier_fraction", g.max_outlier_fraction, 0.0, 0.5);
  g.max_radius_deviation_fraction =
      bounded(h, "calibration.max_radius_deviation_fraction", g.max_radius_deviation_fraction, 0.0, 1.0);
  g.max_axis_ratio = bounded(h, "calibration.max_axis_ratio", g.max_axis_ratio, 1.0, 10.0);
  g.max_misalignment_deg = bounded(h, "calibration.max_misalignment_deg", g.max_misalignment_deg, 0.0, 90.0);
  g.max_hard_iron_uT = bounded(h, "calibration.max_hard_iron_uT", g.max_hard_iron_uT, 0.0, 2000.0);
  const double noise = bounded(h, "calibration.noise_uT", p.calibrator.ellipse.noise_uT, 1e-3, 100.0);
  p.calibrator.plane.noise_uT = p.calibrator.ellipse.noise_uT = noise;
  const double k = bounded(h, "calibration.huber_k", p.calibrator.ellipse.huber_k, 0.1, 10.0);
  p.calibrator.plane.huber_k = p.calibrator.ellipse.huber_k = k;
  p.turn.turn_deg = bounded(h, "calibration.turn_deg", p.turn.turn_deg, 300.0, 1080.0);
  p.turn.max_duration_s = bounded(h, "calibration.max_turn_duration_s", p.turn.max_duration_s, 5.0, 3600.0);
  p.turn.min_points = g.min_points;
  p.turn.straight_footfalls = count(h, "calibration.straight_footfalls", p.turn.straight_footfalls, 0, 100000);
  p.turn.straight_turn_deg = bounded(h, "calibration.straight_turn_deg", p.turn.straight_turn_deg, 0.0, 90.0);

  auto& d = p.disturbance;
  d.field_strength_threshold_fraction =
      bounded(h, "disturbance.field_threshold_pct", 100.0 * d.field_strength_threshold_fraction, 0.1, 100.0) / 100.0;
  d.dip_threshold_deg = bounded(h, "disturbance.dip_threshold_deg", d.dip_threshold_deg, 0.1, 90.0);
  d.turn_rate_threshold_deg_s = bounded(h, "disturbance.turn_rate_threshold_deg_s", d.turn_rate_threshold_deg_s, 0.1, 1000.0);
  d.heading_consistency = h.boolean("disturbance.heading_consistency", d.heading_consistency);
  d.heading_consistency_deg = bounded(h, "disturbance.heading_consistency_deg", d.heading_consistency_deg, 0.1, 180.0);
  d.consistency_sigmas = bounded(h, "disturbance.consistency_sigmas", d.consistency_sigmas, 0.0, 100.0);
  d.relock_measurements =
      static_cast<std::uint32_t>(count(h, "disturbance.relock_measurements", d.relock_measurements, 0, 1000));
  d.hold_measurements =
      static_cast<std::uint32_t>(count(h, "disturbance.hold_measurements", d.hold_measurements, 0, 1000));
  d.startup_window_measurements = static_cast<std::uint32_t>(
      count(h, "disturbance.startup_window_measurements", d.startup_window_measurements, 1, 1000));
  d.flag_until_reference = h.boolean("disturbance.flag_until_reference", d.flag_until_reference);

  auto& f = p.filter;
  f.heading_process_noise_deg2_s = bounded(h, "filter.heading_process_noise_deg2_s", f.heading_process_noise_deg2_s, 0.0, 100.0);
  f.bias_random_walk_deg_s_sqrt_s = bounded(h, "filter.bias_random_walk_deg_s_sqrt_s", f.bias_random_walk_deg_s_sqrt_s, 0.0, 10.0);
  f.turn_noise_fraction = bounded(h, "filter.turn_noise_pct", f.turn_noise_fraction * 100.0, 0.0, 100.0) / 100.0;
  f.bias_prior_sigma_deg_s = bounded(h, "filter.bias_prior_sigma_deg_s", f.bias_prior_sigma_deg_s, 0.0, 10.0);
  f.mag_heading_sigma_deg = bounded(h, "filter.mag_heading_sigma_deg", f.mag_heading_sigma_deg, 0.01, 90.0);
  f.gate_enabled = h.boolean("filter.gate", f.gate_enabled);
  f.gate_chi2 = bounded(h, "filter.gate_chi2", f.gate_chi2, 1.0, 1000.0);
  f.gate_max_consecutive_rejections = static_cast<std::uint32_t>(
      count(h, "filter.gate_max_consecutive_rejections", f.gate_max_consecutive_rejections, 0, 100000));
  return p;
}

std::optional<mag::ReferenceField> reference_field(const Host& h) {
  const auto s = h.site_field();
  if (!s) return std::nullopt;
  mag::ReferenceField r;
  r.latitude_deg = s->latitude_deg;
  r.longitude_deg = s->longitude_deg;
  r.altitude_m = s->altitude_m;
  r.declination_rad = s->declination_rad;
  r.inclination_rad = s->inclination_rad;
  r.total_uT = s->total_uT;
  r.horizontal_uT = s->horizontal_uT;
  return r;
}

class MagnetometerPlugin final : public pdrnav::sdk::HeadingAidPlugin {
 public:
  explicit MagnetometerPlugin(const Host& host)
      : HeadingAidPlugin(host),
        module_(read_params(host), reference_field(host), [host](bool warning, const std::string& line) {
          warning ? host.warn(line) : host.info(line);
        }) {}

  ~MagnetometerPlugin() override {
    try {
      host().info(module_.summary());
    } catch (...) {
    }
  }

  void seed(double heading_rad, double variance_rad2) override { module_.seed(heading_rad, variance_rad2); }

  pdrnav::sdk::HeadingOutput on_footfall(const pdrnav_footfall& f, pdrnav::sdk::SampleRange samples) override {
    mag::ModuleInput in;
    in.t = f.t;
    in.dt_s = f.dt_since_last;
    in.pdr_heading_increment_rad = pdrnav::sdk::motion_heading_increment(f);
    in.rest_heading_correction_rad = f.heading_increment_rad - in.pdr_heading_increment_rad;
    in.has_mag = f.has_mag != 0;
    in.mag_body_uT = Eigen::Vector3d(f.mean_mag[0], f.mean_mag[1], f.mean_mag[2]);
    in.tilt = {f.accel_roll_rad, f.accel_pitch_rad};
    in.accel_bias_mps2 = Eigen::Vector3d(f.accel_bias[0], f.accel_bias[1], f.accel_bias[2]);
    in.fused_absolute = pdrnav::sdk::fused_heading_absolute(f);
    if (samples.navigated()) {
      auto quat = [](const double* q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]); };
      in.footfall_attitude = quat(f.attitude_wxyz);
      for (const pdrnav_imu_sample& s : samples)
        if (s.stance && s.has_mag)
          in.stance_readings.push_back({Eigen::Vector3d(s.mag[0], s.mag[1], s.mag[2]), quat(s.attitude_wxyz)});
    }
    const mag::ModuleOutput m = module_.on_footfall(in);

    pdrnav::sdk::HeadingOutput out = m.has_heading ? pdrnav::sdk::HeadingOutput::absolute(m.heading_rad, m.variance_rad2)
                                                   : pdrnav::sdk::HeadingOutput::none();
    out.flags = (m.disturbed ? PDRNAV_FLAG_DISTURBED : 0u) | (m.calibrating ? PDRNAV_FLAG_CALIBRATING : 0u) |
                (m.has_heading ? 0u : PDRNAV_FLAG_NOT_READY) | (m.rejected ? PDRNAV_FLAG_REJECTED : 0u) |
                (m.calibrated_now ? kFlagCalibratedNow : 0u);
    out.status = m.status;
    out.values = m.values;
    host().report_status(out.flags, out.status);
    return out;
  }

  // Plugin-private flag: a background calibration was accepted at this footfall.
  static constexpr std::uint32_t kFlagCalibratedNow = PDRNAV_FLAG_PLUGIN_FIRST;

 private:
  mag::MagnetometerHeadingModule module_;
};

}  // namespace

PDRNAV_REGISTER_HEADING_AID(MagnetometerPlugin, "magnetometer", "1.0.0", "MIT",
                            "Magnetometer heading: background calibration, disturbance detection, heading Kalman filter",
                            "outdoor", "tunnel")
