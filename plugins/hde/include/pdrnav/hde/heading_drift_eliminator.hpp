#pragma once
// Heuristic drift elimination as one class, apart from the plugin ABI (src/hde_plugin.cpp only
// converts types). At each footfall:
//   stride direction (walked, PDR frame) -> straight-leg detector (spread, and a turn the
//   drift cannot explain)
//   -> grid mode: the leg's nearest dominant direction, gated (max_leg_error, k sigma of the
//      filter's own uncertainty, suspension after repeated refusals) -> the leg is measured
//   -> straight-path mode: a run straight over a curvature window is a stretch of unknown
//      direction -> measured
//   -> DriftFilter [correction, drift rate, leg direction] -> the total correction for the host.
// A leg that turns out to bend is taken back to where it began to bend (a second, confirmed
// filter lags the live one by a curvature window), and short legs do not count right after
// a curve. References: Borenstein, Ojeda & Kwanmuang 2009 (HDR, J. Navigation 62(1):41-58:
// the straight path as reference), Borenstein & Ojeda 2010 (HDE, J. Navigation 63(4):591-606:
// dominant directions), Jimenez et al. 2011/2012 (iHDE/MiHDE: the HDE error as a Kalman
// measurement, and the false snaps of complex buildings). docs/hde.md has the whole story.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pdrnav/hde/dominant_directions.hpp"
#include "pdrnav/hde/drift_filter.hpp"
#include "pdrnav/hde/footfall_input.hpp"
#include "pdrnav/hde/magnetic_noise_estimate.hpp"
#include "pdrnav/hde/straight_leg_detector.hpp"

namespace pdrnav::hde {

enum class Mode { grid, straight_path };

// Every default's reason is in docs/hde.md (and next to its config key in hde_plugin.cpp).
struct HdeParams {
  Mode mode = Mode::grid;
  double grid_rad = 0.0;                       // spacing of the dominant directions
  std::optional<double> building_heading_rad;  // compass; used while the fused heading is absolute
  double max_leg_error_rad = 0.0;  // a leg farther than this from every dominant direction is left alone
  double path_sigma_rad = 0.0;     // the walker's path against the corridor axis, per leg
  double gate_sigmas = 3.0;        // refuse a snap beyond this many sigma of sqrt(P_cc + R)
  std::size_t max_refusals = 3;    // legs refused or off the grid in a row: "not rectilinear"
                                   // (grid); strides refused in a row end a stretch (straight-path)
  std::size_t resume_legs = 3;     // lined-up legs in a row that end the suspension
  std::size_t learn_legs = 2;      // agreeing legs that define a learned grid
  double first_leg_m = 30.0;       // with an absolute heading, one straight leg this long does (0: never)
  bool learn_in_shadow = false;    // learn the grid while inactive
  double turn_noise_fraction = 0.0;  // heading error gained per radian turned (1 sigma)
  // White heading noise (the gyro's angle random walk), rad^2/s; the PDR's own variance growth
  // caps it. A huge value: the PDR's growth as it is (before stop 26).
  double heading_noise_rad2_s = 0.0;
  bool follow_pdr_bias = true;       // carry the PDR's own bias changes into the drift rate
  // After a rest (the PDR's zero angular rate update saw its bias) with no stride measured
  // since the last one, measure the residual drift as 0 with the PDR's own vertical-bias
  // variance (ABI 1.4; skipped without it).
  bool rest_drift_update = true;
  // Straight-path mode: a magnetometer's heading, however disturbed, as a relative measurement
  // (FootfallInput::mag_heading_rad = true heading + an offset b that the filter learns where
  // the stretch-holding begins and lets wander along the path): it carries the heading through
  // bends that the stretches cannot see. Off when use_magnetometer is false.
  bool use_magnetometer = false;
  double mag_stride_sigma_rad = 0.0;        // one footfall's heading, as white noise
  // ... until the walk has measured it on its stretches (MagneticNoiseEstimate), if true.
  bool mag_sigma_measured = true;
  double mag_offset_walk_rad_sqrt_m = 0.0;  // random walk of b per sqrt(metre walked)
  // A straight run under way when the instance is activated (the walk into a tunnel's portal
  // or through a building's door) carries on from the footfall of the run where the host's
  // absolute heading was best known, not from the activation (see anchor_): straight-path
  // mode's stretch, grid mode's leg that learns the grid. Not while a drift_from instance
  // steers: its heading is held by strides, and comes at the seed with its drift.
  bool run_from_last_fix = true;
  StraightLegParams leg;
  DriftFilterParams filter;
};

// The numeric state reported in the values ("state").
enum class HdeState : int {
  shadow = 0,      // inactive: following the host
  learning = 1,    // grid mode, no dominant directions yet: following the host
  tracking = 2,    // correcting with the drift rate, no straight leg now
  snapping = 3,    // a straight leg on a dominant direction (or a tunnel stretch) is measured
  off_grid = 4,    // a straight leg, but off every dominant direction: left alone
  refused = 5,     // a straight leg near a dominant direction, but inconsistent with the filter
  suspended = 6,   // too many refusals: not rectilinear here, not correcting
  curve_taken_back = 7,  // a leg turned out to be a curve: its snap was undone
};

struct HdeOutput {
  bool has_correction = false;  // HEADING_CORRECTION with correction_rad (total) and variance
  double correction_rad = 0.0;
  double variance_rad2 = 0.0;
  HdeState state = HdeState::shadow;
  bool not_ready = false;    // no grid reference yet
  bool calibrating = false;  // learning the grid
  bool rejected = false;     // a leg or stride was refused at this footfall
  bool degraded = false;     // suspended
  bool measured = false;     // a snap updated the filter at this footfall
  std::string status;
  std::vector<std::pair<std::string, double>> values;
};

struct HdeStatistics {
  std::uint64_t footfalls = 0;
  std::uint64_t legs_snapped = 0;   // legs (grid) or stretches (straight-path) that updated the filter
  std::uint64_t strides_used = 0;   // stride measurements applied
  std::uint64_t legs_off_grid = 0;
  std::uint64_t refusals = 0;       // legs (grid) or strides (straight-path) refused by the gate
  std::uint64_t suspensions = 0;
  std::uint64_t legs_taken_back = 0;  // curves found after their snap
  std::uint64_t overridden = 0;       // another aid steered the host: re-synchronised
  std::uint64_t mag_used = 0;         // magnetic headings measured (straight-path)
  std::uint64_t mag_refused = 0;      // and refused by the gate
};

class HeadingDriftEliminator {
 public:
  explicit HeadingDriftEliminator(const HdeParams& p);

  // The host's handover at activation (compass heading, rad; variance, rad^2): applied at the
  // next footfall as the correction that reproduces it.
  void seed(double fused_heading_rad, double variance_rad2);
  void set_active(bool active);
  HdeOutput on_footfall(const FootfallInput& in);

  const HdeParams& params() const { return p_; }
  const HdeStatistics& statistics() const { return stats_; }
  const DriftFilter& filter() const { return filter_; }
  const DominantDirections& grid() const { return grid_; }
  bool suspended() const { return suspended_; }
  std::string summary() const;

 private:
  enum class LegState { none, applied, off_grid, refused, lined_up, done };
  void follow_host(const FootfallInput& in);
  void reset_leg();
  void end_leg(LegBreak why, double t);
  void grid_step(const FootfallInput& in, HdeOutput& out, LegBreak brk);
  void classify_leg(double t, HdeOutput& out);
  void count_miss(const std::string& why);
  void straight_path_step(const FootfallInput& in, HdeOutput& out, LegBreak brk);
  void feed_leg(double t, HdeOutput& out);
  bool measure(DriftFilter& f, const LegStride& s, double t, HdeOutput* out);
  void update_grid_reference(const FootfallInput& in);
  void offer_for_learning(const FootfallInput& in);
  void observe_magnetometer(const FootfallInput& in);
  void observe_magnetometer_in_shadow(const FootfallInput& in);
  void update_turn_reference();
  void update_anchor(const FootfallInput& in);
  bool carry_run_from_anchor(double t_s);
  // Of one magnetic heading, rad^2: as the estimate measured it once ready, else the prior.
  double mag_variance(const MagneticNoiseEstimate& e) const;
  void fill_values(const FootfallInput& in, HdeOutput& out) const;

  HdeParams p_;
  // Two filters while a leg is measured: the live one takes every stride of the leg at once
  // (its correction is the output); the confirmed one takes a stride only once the leg has
  // gone on straight after it (window_strides in grid mode, curvature_window_m in
  // straight-path mode), so that when the leg turns out to bend, the live filter is taken
  // back to it and what the bend's first strides did is undone.
  DriftFilter filter_;
  DriftFilter confirmed_;
  // Grid learning: a leg's direction, fitted with the drift along it from the correction the
  // host had when the leg began (see offer_for_learning).
  DriftFilter leg_fit_;
  std::optional<std::uint64_t> leg_fit_id_;  // first stride of the leg it fits
  std::uint64_t leg_fit_next_ = 0;           // first stride id it has not measured
  // Inactive: the host-following filter as it was at the footfall of the current run where the
  // host's heading was absolute and best known (the magnetometer's last fix before a portal or
  // a door), predicted since without a stride. Activated during that run, the stretch (or the
  // leg that learns the grid) starts from it, so the run's strides fit the drift since that
  // fix, where a seed taken at the activation would hold what the host's coasting gained since
  // then as a fixed offset.
  struct Anchor {
    DriftFilter filter;
    std::uint64_t run = 0;       // first stride of the run it belongs to
    std::uint64_t stride = 0;    // the stride of its footfall
    double host_variance = 0.0;  // the host's heading variance there
  };
  std::optional<Anchor> anchor_;
  StraightLegDetector detector_;
  DominantDirections grid_;
  HdeStatistics stats_;

  bool active_ = true;
  std::optional<std::pair<double, double>> pending_seed_;
  bool started_ = false;
  double last_pdr_variance_ = 0.0;
  double last_bias_ = 0.0;
  std::uint64_t strides_at_rest_ = 0;  // stats_.strides_used at the last rest
  bool have_bias_ = false;
  std::optional<double> last_output_;  // the correction we gave at the previous footfall
  double mag_calibration_ = 0.0;       // FootfallInput::mag_calibration the offset belongs to
  MagneticNoiseEstimate mag_noise_;    // what one magnetic heading is worth, measured
  double mag_noise_reference_ = 0.0;   // the offset when it began: its residuals are z - c - this
  // Inactive: the same measure, taken on the disturbed readings of straight runs against the
  // host's heading, so that an instance activated after a disturbed straight it only shadowed
  // (a tunnel entered while a corridor's grid steered) starts from the structure's measured
  // field, not from the prior, in the bend that follows. It belongs to one disturbance: a
  // clean stretch as long as the smallest batch, or a new calibration, starts it again.
  struct ShadowMagNoise {
    MagneticNoiseEstimate estimate;
    double reference = 0.0;     // the first residual z - c: the others are taken against it
    double calibration = -1.0;  // FootfallInput::mag_calibration it belongs to
    std::size_t clean_in_row = 0;
    std::uint64_t run = 0;      // first stride of the run its current windows are in
    // The offset z - c as the live filter would learn it (a random walk per metre, read at
    // the measured weight), less the reference: the activation's filters start from it.
    double offset = 0.0;
    double offset_variance = -1.0;  // < 0: none yet
  };
  ShadowMagNoise shadow_mag_noise_;
  // The offset (rad) and its variance that the next activation's filters start from.
  std::optional<std::pair<double, double>> shadow_offset_;

  LegState leg_state_ = LegState::none;
  std::uint64_t leg_id_ = 0;  // id of the current leg's first stride
  double leg_direction_rad_ = 0.0;  // dominant direction of the current leg (fused frame)
  double leg_offset_rad_ = 0.0;     // the leg's offset from it
  bool leg_counted_ = false;        // the current leg has been counted (off grid / lined up)
  std::uint64_t next_live_ = 0;       // first stride id not yet measured by filter_
  std::uint64_t next_confirmed_ = 0;  // and by confirmed_

  // After a curve, short straight-looking runs are most likely more of it: a leg counts again
  // after a turn, a stop or a short stride, or once it has been straight for longer than that
  // curve could stay within the spread tolerance (at most a curvature window).
  bool curve_cooldown_ = false;
  double cooldown_length_m_ = 0.0;
  // Straight-path: the first stride of the run that a curve's break began (its first
  // cooldown_length_m_ are not measured); no run while it is max().
  std::uint64_t after_curve_run_ = std::numeric_limits<std::uint64_t>::max();
  bool suspended_ = false;
  std::size_t refusals_in_row_ = 0;  // straight-path: strides refused in a row
  std::size_t misses_in_row_ = 0;    // grid: legs off the grid or refused in a row
  std::size_t lined_up_in_row_ = 0;
  std::string last_event_;  // for the status line
  bool taken_back_now_ = false;
};

}  // namespace pdrnav::hde
