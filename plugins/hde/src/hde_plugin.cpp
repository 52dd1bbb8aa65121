// The "hde" heading-aiding plugin: the ABI glue around HeadingDriftEliminator. Reads the
// instance's params (every default with its reason below; docs/hde.md has the whole story),
// turns footfalls into FootfallInput and the eliminator's output into a HEADING_CORRECTION.
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "pdrnav/hde/heading_drift_eliminator.hpp"
#include "pdrnav/sdk/heading_aid_plugin.hpp"

namespace {

namespace hde = pdrnav::hde;
using pdrnav::sdk::ConfigProblem;
using pdrnav::sdk::Host;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kDegPerHour = kDeg / 3600.0;

std::string key_name(const char* key) { return std::string("params.") + key; }

// A number param that must lie in [lo, hi]; the host's FILE:LINE covers wrong types only.
double bounded(const Host& h, const char* key, double def, double lo, double hi) {
  const double v = h.number(key, def);
  if (!(v >= lo && v <= hi))
    throw ConfigProblem(key_name(key) + ": " + std::to_string(v) + " is outside [" + std::to_string(lo) + ", " +
                        std::to_string(hi) + "]");
  return v;
}

std::size_t count(const Host& h, const char* key, std::size_t def, double lo, double hi) {
  const double v = bounded(h, key, static_cast<double>(def), lo, hi);
  if (v != std::floor(v)) throw ConfigProblem(key_name(key) + ": expected a whole number");
  return static_cast<std::size_t>(v);
}

// params.magnetometer: the instance whose heading straight-path mode measures ("": none).
std::string magnetometer_instance(const Host& h) { return h.text("magnetometer", ""); }

// params.drift_from: the instances (comma-separated, each configured before this one) whose
// drift this one takes over while it shadows them, "" none: another HDE instance's drift,
// learnt on the straights before the handover (docs/hde.md, stop 32).
std::vector<std::string> drift_sources(const Host& h) {
  std::vector<std::string> names;
  std::string list = h.text("drift_from", "");
  std::size_t at = 0;
  while (at <= list.size()) {
    std::size_t end = list.find(',', at);
    if (end == std::string::npos) end = list.size();
    std::string name = list.substr(at, end - at);
    name.erase(0, name.find_first_not_of(" \t"));
    name.erase(name.find_last_not_of(" \t") + 1);
    if (!name.empty()) names.push_back(name);
    at = end + 1;
  }
  return names;
}

hde::HdeParams read_params(const Host& h) {
  hde::HdeParams p;
  const std::string mode = h.text("mode", "grid");
  if (mode == "grid")
    p.mode = hde::Mode::grid;
  else if (mode == "straight-path")
    p.mode = hde::Mode::straight_path;
  else
    throw ConfigProblem("params.mode: must be grid or straight-path, not '" + mode + "'");

  // Corridors meet at right angles in most buildings (HDE's premise); 45 adds the diagonal
  // wings some have, at the price of twice the chance that a stray leg lines up.
  const double grid = h.number("grid_deg", 90.0);
  if (grid != 90.0 && grid != 45.0) throw ConfigProblem("params.grid_deg: must be 90 or 45");
  p.grid_rad = grid * kDeg;
  // Compass heading of one corridor direction; only usable while the fused heading is absolute.
  const double building = h.number("building_heading_deg", std::numeric_limits<double>::quiet_NaN());
  if (!std::isnan(building)) p.building_heading_rad = bounded(h, "building_heading_deg", 0.0, -360.0, 360.0) * kDeg;
  // A corridor leg lies within ~2 deg (1 sigma) of its axis: the walker's path (1.5 deg) plus
  // what the heading gained since the last snap (about 1 deg per corner for a foot-mounted
  // MEMS INS, 0.5 deg per minute at 30 deg/h) plus the window's noise (1 deg); 5 deg is 2.5
  // sigma of that, while a 45-deg wing is 45 deg off and the diagonal of a hall only lines up
  // by chance (10/90 of random directions). At most a quarter of the grid, so that the
  // nearest direction is never ambiguous.
  p.max_leg_error_rad = bounded(h, "max_leg_error_deg", 5.0, 0.1, grid / 4.0) * kDeg;
  // 4 strides (~5 m): the shortest corridor leg worth a snap; with 2-deg strides its mean is
  // good to 1 deg, and fewer strides cannot tell a corridor from the exit of a turn.
  p.leg.window_strides = count(h, "window_strides", 4, 2, 100);
  // 3 sigma of one stride's direction about the window mean.
  p.leg.spread_rad = bounded(h, "spread_deg", 6.0, 0.1, 45.0) * kDeg;
  // A walking stride (same foot) is 1.0-1.6 m; below 0.5 m the walker stands, shuffles or
  // turns on the spot, and a 2-cm position error is already 2.3 deg of direction.
  p.leg.min_stride_m = bounded(h, "min_stride_m", 0.5, 0.0, 10.0);
  // A stride takes 1.0-1.4 s (up to 2 s walking slowly): a longer gap means the walker stood.
  p.leg.max_stride_interval_s = bounded(h, "max_stride_interval_s", 3.0, 0.1, 3600.0);
  // One stride's walked direction: the foot lands +-2 cm sideways of its line (step-width
  // variability) at both ends of a 1.3-m stride (1.3 deg), plus the INS's own stride noise.
  p.leg.stride_sigma_rad = bounded(h, "stride_sigma_deg", 2.0, 0.05, 30.0) * kDeg;
  // A walker keeps a corridor's line to ~0.25 m over a 10-m leg: 1.5 deg per leg.
  p.path_sigma_rad = bounded(h, "path_sigma_deg", 1.5, 0.0, 30.0) * kDeg;
  // 3 sigma: a consistent filter refuses 0.3 % of true corridor legs.
  p.gate_sigmas = bounded(h, "gate_sigmas", 3.0, 1.0, 100.0);
  // Legs in a row that are refused or off the grid: in a rectilinear building a leg misses
  // now and then (a diagonal through a lobby, 0.3 % refused by chance), three in a row mean
  // an open hall, a wing at another angle or a curved part: stop correcting there.
  // Straight-path mode: strides refused in a row end the stretch.
  p.max_refusals = count(h, "max_refusals", 3, 1, 100000);
  // A random direction lines up within +-5 deg of a 90-deg grid 11 % of the time, three legs
  // in a row 0.14 %: then the grid holds here again.
  p.resume_legs = count(h, "resume_legs", 3, 1, 100000);
  // Two agreeing legs, in different directions (90 or 180 deg apart): one could be the
  // diagonal of an entrance hall, and legs along one direction agree modulo any grid.
  p.learn_legs = count(h, "learn_legs", 2, 1, 8);
  // With an absolute heading, one straight leg of 30 m makes the grid: longer than an
  // entrance hall's diagonal, and long enough (23 s) for the drift to matter along it.
  p.first_leg_m = bounded(h, "first_leg_m", 30.0, 0.0, 10000.0);
  // Inactive usually means outdoors, where straight legs follow streets, not this building.
  p.learn_in_shadow = h.boolean("learn_in_shadow", false);
  // A straight run under way at the activation (the approach to a portal, or to a door) is
  // measured from the host's last well-known absolute heading on it, not from the handover,
  // which holds whatever the host gained while coasting from there (docs/hde.md).
  p.run_from_last_fix = h.boolean("run_from_last_fix", true);
  // The turn test fits the walked direction over this trailing distance (slope error
  // 2 deg * sqrt(12 L) / W^1.5 with L = 1.3 m strides); also how far behind the live filter the
  // confirmed one measures, and the longest wait after a curve. Buildings: 60 m, a long
  // corridor, resolves a 1000-m-radius bend on the fit alone. Tunnels (straight-path): their
  // bends are gentle (rail and road tunnels curve at 300-3000 m radius), and against a drift
  // known to ~40 deg/h the 60-m fit resolves only ~900 m at 3 sigma: gentler bends were taken
  // for drift and flattened (stop 30: a 900-m bend, 25 deg lost). 90 m resolves ~1600 m.
  p.leg.curvature_window_m =
      bounded(h, "curvature_window_m", p.mode == hde::Mode::straight_path ? 90.0 : 60.0, 1.0, 10000.0);
  // A run turns beyond what the drift explains when its trend is 3 sigma off (fit and drift).
  p.leg.curvature_sigmas = bounded(h, "curvature_sigmas", 3.0, 1.0, 100.0);
  // The residual vertical-gyro drift after the PDR's start rest: MEMS bias instability of
  // the project's reference class (80 deg/h, docs/simulator.md), also what a 10-s rest
  // leaves of a 4-deg/sqrt(h) angle random walk.
  p.filter.drift_prior_sigma_rad_s = bounded(h, "drift_prior_deg_h", 80.0, 0.0, 100000.0) * kDegPerHour;
  // That instability wanders with a ~10-min correlation time: 80 * sqrt(2/600) deg/h per sqrt(s).
  p.filter.drift_walk_rad_s_sqrt_s = bounded(h, "drift_walk_deg_h_sqrt_s", 4.6, 0.0, 10000.0) * kDegPerHour;
  p.leg.drift_walk_rad_s_sqrt_s = p.filter.drift_walk_rad_s_sqrt_s;
  // A turn costs a foot-mounted MEMS INS ~1 % of its angle (gyro scale factor, 0.1-0.5 % on
  // datasheets, and the foot's swing dynamics); the PDR's variance does not grow for it.
  p.turn_noise_fraction = bounded(h, "turn_noise_pct", 1.0, 0.0, 100.0) / 100.0;
  // The gyro's angle random walk: the white part of the heading noise (the PDR's variance
  // growth holds its inflated gyro noise and its bias uncertainty, which the drift state
  // models). 4.9e-3 deg^2/s is the reference design's nIMU, 4.2 deg/sqrt(h), as the
  // magnetometer module's filter has it; MEMS foot units range from 0.3 (LORD 3DM-GX5) to
  // 5 deg/sqrt(h).
  p.heading_noise_rad2_s = bounded(h, "heading_noise_deg2_s", 4.9e-3, 0.0, 1e6) * kDeg * kDeg;
  // The PDR re-estimates its gyro bias in rests: its drift changes, so must the residual.
  p.follow_pdr_bias = h.boolean("follow_pdr_bias", true);
  // A rest tells the PDR its bias: what drift is left is what the PDR still does not know.
  p.rest_drift_update = h.boolean("rest_drift_update", true);
  // Straight-path mode's relative magnetic measurement (docs/hde.md): the instance named here
  // (configured before this one) gives its heading at every footfall.
  p.use_magnetometer = !magnetometer_instance(h).empty();
  if (p.use_magnetometer && p.mode != hde::Mode::straight_path)
    throw ConfigProblem("params.magnetometer: only in mode straight-path");
  // Rails or rebar 1-2 m away scatter the heading by 6-9 deg from stride to stride, in a
  // pattern tens of metres (20-30 strides) long; as white noise that is worth
  // 8 deg * sqrt(2 * 12 strides) = 40 deg per footfall: 200 footfalls pin the offset to 3 deg.
  p.mag_stride_sigma_rad = bounded(h, "mag_sigma_deg", 40.0, 1.0, 180.0) * kDeg;
  // That is a guess about a structure nobody measured: once ~125 m of stretches have shown
  // how this one's pattern averages out (batch means of the readings' residuals), their
  // figure replaces it (docs/hde.md, stop 30).
  p.mag_sigma_measured = h.boolean("mag_sigma_measured", true);
  // The disturbance's mean changes as the structure does: a field fixed to the tunnel turns
  // against the Earth's in a bend (a 2-uT field against a 15-uT horizontal one: up to 0.13 rad
  // of offset per radian turned). 0.05 deg/sqrt(m): 1.2 deg over a 600-m stretch.
  p.mag_offset_walk_rad_sqrt_m = bounded(h, "mag_offset_walk_deg_sqrt_m", 0.05, 0.0, 100.0) * kDeg;
  return p;
}

// The body-frame direction of the world's up: the bottom row of the attitude (body -> ENU).
std::array<double, 3> body_up(const pdrnav_footfall& f) {
  const double w = f.attitude_wxyz[0], x = f.attitude_wxyz[1], y = f.attitude_wxyz[2], z = f.attitude_wxyz[3];
  return {2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)};
}

// The vertical (up) component of the PDR's body-frame gyro bias: what turns its heading.
double vertical_bias(const pdrnav_footfall& f) {
  const auto u = body_up(f);
  return u[0] * f.gyro_bias[0] + u[1] * f.gyro_bias[1] + u[2] * f.gyro_bias[2];
}

// Its variance u' P u (ABI 1.4); NaN from an older host.
double vertical_bias_variance(const pdrnav_footfall& f) {
  if (!pdrnav_has_field(&f, pdrnav_footfall, gyro_bias_covariance)) return std::numeric_limits<double>::quiet_NaN();
  const auto u = body_up(f);
  double v = 0.0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) v += u[r] * f.gyro_bias_covariance[3 * r + c] * u[c];
  return v;
}

class HdePlugin final : public pdrnav::sdk::HeadingAidPlugin {
 public:
  explicit HdePlugin(const Host& host)
      : HeadingAidPlugin(host),
        hde_(read_params(host)),
        magnetometer_(magnetometer_instance(host)),
        drift_from_(drift_sources(host)),
        drift_warned_(drift_from_.size(), false) {}

  ~HdePlugin() override {
    try {
      host().info(hde_.summary());
    } catch (...) {
    }
  }

  void seed(double heading_rad, double variance_rad2) override { hde_.seed(heading_rad, variance_rad2); }
  void set_active(bool active) override { hde_.set_active(active); }

  pdrnav::sdk::HeadingOutput on_footfall(const pdrnav_footfall& f, pdrnav::sdk::SampleRange) override {
    hde::FootfallInput in;
    in.t_s = f.t;
    in.dt_s = f.dt_since_last;
    in.step_east_m = f.step[0];
    in.step_north_m = f.step[1];
    in.rest_heading_correction_rad = f.heading_increment_rad - pdrnav::sdk::motion_heading_increment(f);
    in.motion_heading_increment_rad = pdrnav::sdk::motion_heading_increment(f);
    if (pdrnav_has_field(&f, pdrnav_footfall, rest_position_correction)) {
      in.step_east_m -= f.rest_position_correction[0];
      in.step_north_m -= f.rest_position_correction[1];
      in.rest = in.rest_heading_correction_rad != 0.0 || f.rest_position_correction[0] != 0.0 ||
                f.rest_position_correction[1] != 0.0 || f.rest_position_correction[2] != 0.0;
    }
    in.pdr_heading_rad = f.heading_rad;
    in.pdr_heading_variance_rad2 = f.heading_variance;
    in.pdr_vertical_gyro_bias_rad_s = vertical_bias(f);
    in.pdr_vertical_gyro_bias_variance = vertical_bias_variance(f);
    in.fused_heading_rad = f.fused_heading_rad;
    in.fused_heading_variance_rad2 = f.fused_heading_variance_rad2;
    in.fused_absolute = pdrnav::sdk::fused_heading_absolute(f);
    if (!magnetometer_.empty()) hear_magnetometer(in);
    hear_drift(in);

    const hde::HdeOutput o = hde_.on_footfall(in);
    pdrnav::sdk::HeadingOutput out = o.has_correction
                                         ? pdrnav::sdk::HeadingOutput::correction(o.correction_rad, o.variance_rad2)
                                         : pdrnav::sdk::HeadingOutput::none();
    out.flags = (o.not_ready ? PDRNAV_FLAG_NOT_READY : 0u) | (o.calibrating ? PDRNAV_FLAG_CALIBRATING : 0u) |
                (o.rejected ? PDRNAV_FLAG_REJECTED : 0u) | (o.degraded ? PDRNAV_FLAG_DEGRADED : 0u) |
                (o.measured ? kFlagMeasured : 0u);
    out.status = o.status;
    out.values = o.values;
    host().report_status(out.flags, out.status);
    return out;
  }

  // Plugin-private flag: a straight leg (or stretch) updated the filter at this footfall.
  static constexpr std::uint32_t kFlagMeasured = PDRNAV_FLAG_PLUGIN_FIRST;

 private:
  // The magnetometer instance's heading at this footfall, once it is calibrated (an
  // uncalibrated boot's hard iron turns with the foot: no relative measure either).
  void hear_magnetometer(hde::FootfallInput& in) {
    const auto o = host().aid_output(magnetometer_.c_str());
    if (!o) {
      if (!warned_)
        host().warn("params.magnetometer: instance '" + magnetometer_ +
                    "' has not spoken before this one (configure it earlier in aiding.instances); "
                    "straight-path mode runs without it");
      warned_ = true;
      return;
    }
    if (o->flags & PDRNAV_FLAG_CALIBRATING) return;
    const auto heading = pdrnav::sdk::named_value(*o, "mag_heading_deg");
    if (!heading) return;
    in.mag_heading_rad = *heading * kDeg;
    in.mag_calibration = pdrnav::sdk::named_value(*o, "calibrations").value_or(0.0);
    in.mag_disturbed = (o->flags & PDRNAV_FLAG_DISTURBED) != 0;
  }

  // The drift of the first instance of params.drift_from that steers the host (its output is
  // not none) and says one. Only instances configured before this one have spoken.
  void hear_drift(hde::FootfallInput& in) {
    for (std::size_t i = 0; i < drift_from_.size(); ++i) {
      const std::string& name = drift_from_[i];
      const auto o = host().aid_output(name.c_str());
      if (!o && !drift_warned_[i]) {
        host().warn("params.drift_from: instance '" + name +
                    "' has not spoken before this one (configure it earlier in aiding.instances); "
                    "its drift is not heard");
        drift_warned_[i] = true;
      }
      if (!o || o->kind == PDRNAV_OUTPUT_NONE) continue;
      const auto drift = pdrnav::sdk::named_value(*o, "drift_deg_h");
      const auto sigma = pdrnav::sdk::named_value(*o, "drift_sigma_deg_h");
      if (!drift || !sigma || !std::isfinite(*drift) || !std::isfinite(*sigma)) continue;
      in.host_drift_rad_s = *drift * kDegPerHour;
      in.host_drift_variance = (*sigma * kDegPerHour) * (*sigma * kDegPerHour);
      return;
    }
  }

  hde::HeadingDriftEliminator hde_;
  std::string magnetometer_;
  std::vector<std::string> drift_from_;
  std::vector<bool> drift_warned_;
  bool warned_ = false;
};

}  // namespace

PDRNAV_REGISTER_HEADING_AID(HdePlugin, "hde", "1.0.0", "MIT",
                            "Heuristic drift elimination: straight legs along a building's dominant directions "
                            "(or a tunnel's straight stretches) correct the heading drift",
                            "indoor", "tunnel")
