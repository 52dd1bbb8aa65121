#pragma once
// Magnetic disturbance detection (paper section 4.1) plus a dip-angle criterion (beyond the
// paper: a ferrous object bends the field before it changes its strength much). One call
// per footfall that has a calibrated magnetometer reading; the flag says whether the heading
// filter may use it (section 4.2 updates only while the flag is down).
#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>
#include <limits>
#include <optional>

#include <Eigen/Core>

namespace pdrnav::magnetometer {

struct DisturbanceParams {
  // The defaults sit at the tight end of the usual ranges (field 5-10 %, dip 2-5 deg, turn
  // rates within a few deg/s): stance-averaged, body-frame-calibrated readings are steady.
  // On the simulated trail (nIMU errors, 0.3 uT noise) clean footfalls stay within 0.45 %,
  // 0.6 deg and 0.75 deg/s; the LORD walks' sensor within (see docs/accuracy.md).
  // Criterion 1 (section 4.1): |F - F_ref| / F_ref above this flags.
  double field_strength_threshold_fraction = 0.04;
  // Dip criterion: |I - I_ref| above this flags.
  double dip_threshold_deg = 2.0;
  // Criterion 2 (section 4.1): |magnetometer rate of turn - PDR rate of turn| above this,
  // against the last reading nothing fired on.
  double turn_rate_threshold_deg_s = 3.0;
  // Rates over shorter intervals than this are divided by this instead: two 1.5-deg-noisy
  // headings 0.1 s apart would otherwise "disagree" by 20 deg/s.
  double min_turn_rate_interval_s = 0.5;
  // Intervals longer than this (a gap in the magnetometer data) skip the rate criterion.
  double max_turn_rate_interval_s = 5.0;
  // Heading consistency (beyond the paper): the magnetometer heading against the heading
  // carried from the last trusted reading by the gyros (the heading filter's prediction).
  // A steel rail or a wall bends the field slowly and sideways: 8 deg of heading from 3 uT
  // moves neither the strength, the dip nor the rate of turn past their thresholds. Flags
  // when |mag - predicted| exceeds max(this, consistency_sigmas * the prediction's sigma).
  bool heading_consistency = true;
  double heading_consistency_deg = 3.0;
  double consistency_sigmas = 3.0;
  // A prediction can be wrong too (gyro drift through a long disturbance): after this many
  // readings in a row on which only this criterion fired, all within heading_consistency_deg
  // of each other in their offset to the prediction, the magnetometer is believed again
  // (DisturbanceResult::relock) and the filter re-seeded from it.
  std::uint32_t relock_measurements = 5;
  // "The flag stays in effect for several subsequent magnetometer measurements." One: at a
  // reading per footfall (~1.4 m apart) a steel object rarely spans more, and every held
  // reading outside it is a false flag (3 held 7 % of a steel building's clean footfalls).
  std::uint32_t hold_measurements = 1;

  // Start-up reference (used when no IGRF reference is set): the median of a window of this
  // many measurements, accepted only if every one of them lies within the tolerances below
  // of that median; otherwise the window slides on by one measurement.
  std::uint32_t startup_window_measurements = 10;
  double startup_field_tolerance_fraction = 0.04;
  double startup_dip_tolerance_deg = 2.0;
  // Until a reference exists the field and dip cannot be judged: flag (conservative, the
  // paper's preference) or let the turn-rate criterion alone decide.
  bool flag_until_reference = true;
};

struct DisturbanceInput {
  double field_magnitude_uT = 0.0;   // calibrated |m|
  double dip_rad = 0.0;              // inclination, positive down (see field_geometry)
  double mag_heading_rad = 0.0;      // compass, clockwise from north
  // PDR (gyro) heading change, clockwise-positive, and the time since the previous footfall.
  double pdr_heading_increment_rad = 0.0;
  double dt_s = 0.0;
  // The gyro-propagated heading from the last trusted reading (compass, rad) and its
  // variance (rad^2); NaN when there is none yet (the criterion then stays silent).
  double predicted_heading_rad = std::numeric_limits<double>::quiet_NaN();
  double predicted_variance_rad2 = std::numeric_limits<double>::quiet_NaN();
};

struct DisturbanceResult {
  bool disturbed = false;            // the flag: do not use this measurement
  // Which criteria fired on this measurement (not counting the hold).
  bool field_strength = false;
  bool dip = false;
  bool turn_rate = false;
  bool heading = false;              // disagrees with the gyro-propagated heading
  bool relock = false;               // ...but steadily so while all else is clean: trust it again
  bool held = false;                 // flagged only because an earlier one fired
  bool no_reference = false;         // flagged because the start-up reference is not ready
  bool invalid_input = false;        // a non-finite input
  // Residuals, for logging (NaN when the criterion could not be evaluated).
  double field_error_fraction = 0.0;
  double dip_error_rad = 0.0;
  double turn_rate_error_rad_s = 0.0;
  double heading_error_rad = 0.0;    // mag - predicted, wrapped
};

struct DisturbanceStatistics {
  std::uint64_t measurements = 0;
  std::uint64_t flagged = 0;              // including held and no-reference measurements
  std::uint64_t field_strength_triggers = 0;
  std::uint64_t dip_triggers = 0;
  std::uint64_t turn_rate_triggers = 0;
  std::uint64_t heading_triggers = 0;
  std::uint64_t relocks = 0;
  std::uint64_t held = 0;
  std::uint64_t no_reference = 0;
  std::uint64_t invalid_inputs = 0;
  std::uint64_t episodes = 0;             // rising edges of the flag
  std::uint64_t startup_windows_rejected = 0;
};

struct FieldReference {
  double field_magnitude_uT = 0.0;
  double dip_rad = 0.0;
  bool from_igrf = false;
};

// Magnitude and dip of a calibrated body-frame (FLU) field, levelled with the accelerometer
// tilt (ZYX Euler, levelled = Ry(pitch) Rx(roll) m). Dip is positive when the field points
// below the horizon (northern hemisphere), i.e. I = atan2(-m_up, |m_horizontal|).
struct FieldGeometry {
  double magnitude_uT = 0.0;
  double dip_rad = 0.0;
};
FieldGeometry field_geometry(const Eigen::Vector3d& corrected_body_uT, double roll_rad,
                             double pitch_rad);

class DisturbanceDetector {
 public:
  explicit DisturbanceDetector(const DisturbanceParams& params = {});

  // IGRF F and I for a known site; replaces any start-up reference.
  void set_reference(double field_magnitude_uT, double dip_rad);
  const std::optional<FieldReference>& reference() const { return reference_; }

  // One magnetometer measurement at a footfall.
  DisturbanceResult update(const DisturbanceInput& in);
  // A footfall without a usable magnetometer reading: its PDR increment and interval are
  // carried into the next rate comparison so both rates cover the same interval.
  void skip(double pdr_heading_increment_rad, double dt_s);

  bool disturbed() const { return last_disturbed_; }
  const DisturbanceStatistics& statistics() const { return stats_; }
  const DisturbanceParams& params() const { return p_; }
  // Forget everything, including the reference (e.g. after a new calibration).
  void reset();

 private:
  void feed_startup(double field_uT, double dip_rad);

  DisturbanceParams p_;
  std::optional<FieldReference> reference_;
  std::deque<Eigen::Vector2d> startup_;  // (field uT, dip rad)
  std::optional<double> prev_mag_heading_rad_;
  double pdr_increment_since_prev_rad_ = 0.0;
  double dt_since_prev_s_ = 0.0;
  std::uint32_t hold_remaining_ = 0;
  // Offsets to the prediction of the current run of heading-only flags.
  std::vector<double> heading_only_run_;
  bool last_disturbed_ = false;
  DisturbanceStatistics stats_;
};

}  // namespace pdrnav::magnetometer
