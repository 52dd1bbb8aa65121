#pragma once
// The magnetometer heading module as one class, apart from the plugin ABI (the plugin glue
// in magnetometer_plugin.cpp only converts types): at each footfall
//   stance-mean field -> levelled with the accelerometer tilt (Eq. 1's tilt compensation)
//   -> calibration (Eqs. 2-15, learned in the background at full turns, section 3.5)
//   -> true heading (+ declination) -> disturbance check (section 4.1)
//   -> heading Kalman filter [heading, bias] (section 4.2, Eqs. 16-22)
//   -> the absolute heading and its variance for the host's fusion.
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pdrnav/magnetometer/calibration_gates.hpp"
#include "pdrnav/magnetometer/calibration_store.hpp"
#include "pdrnav/magnetometer/calibration_turn_detector.hpp"
#include "pdrnav/magnetometer/disturbance_detector.hpp"
#include "pdrnav/magnetometer/heading_filter.hpp"
#include "pdrnav/magnetometer/levelling_offset.hpp"
#include "pdrnav/magnetometer/magnetometer_calibration.hpp"

namespace pdrnav::magnetometer {

// The site's IGRF field (the host's site_field service).
struct ReferenceField {
  double latitude_deg = 0.0, longitude_deg = 0.0, altitude_m = 0.0;
  double declination_rad = 0.0;
  double inclination_rad = 0.0;  // positive down
  double total_uT = 0.0;
  double horizontal_uT = 0.0;
};

struct ModuleParams {
  CalibratorOptions calibrator;
  CalibrationGateParameters gates = background_gates();
  TurnDetectorParams turn;
  DisturbanceParams disturbance;
  HeadingFilterParams filter;
  LevellingOffsetParams levelling;     // measured at every full turn whose fit passes the gates
  bool background_calibration = true;  // fit at every full turn (section 3.5)
  std::string calibration_file;        // load at start, write each accepted fit; "" = neither
  // Declination (rad, east): explicit, else the site's IGRF value, else 0 (magnetic headings).
  std::optional<double> declination_rad;
  // With a known site, scale the corrected horizontal field to IGRF's H and fix the vertical
  // offset to IGRF's Z, so field strength and dip can be judged against IGRF.
  bool scale_to_reference = true;
  // Steer the heading with readings taken as they come before any calibration exists (only
  // for a sensor whose own factory calibration is trusted). Either way they are watched for
  // disturbances.
  bool aid_uncalibrated = false;

  // One point per footfall: a 3.5-m calibration circle gives ~16 points ~25 deg apart.
  static CalibrationGateParameters background_gates() {
    CalibrationGateParameters g;
    g.min_points = 12;
    g.max_azimuth_gap_deg = 45.0;
    return g;
  }
};

struct ModuleInput {
  double t = 0.0;
  double dt_s = 0.0;                   // since the previous footfall
  double pdr_heading_increment_rad = 0.0;  // of the motion (without the rest correction below)
  // What the PDR filter corrected while the walker stood (Footfall::rest_*): its own drift
  // since its previous rest, clockwise.
  double rest_heading_correction_rad = 0.0;
  bool has_mag = false;
  Eigen::Vector3d mag_body_uT = Eigen::Vector3d::Zero();  // stance mean, body FLU
  Tilt tilt;                           // accelerometer roll/pitch at the footfall
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();  // the PDR filter's, body
  bool fused_absolute = true;          // whether the host's heading (a seed) is absolute
  // From a host that passes each sample's attitude (ABI 1.2): the stance's readings with the
  // PDR attitude (body FLU -> ENU) of each, and the attitude at the footfall. The heading is
  // then levelled sample by sample and referred to the footfall's attitude: a foot rolls
  // and turns during its stance, and a plain stance mean blurs that into the reading.
  struct StanceReading {
    Eigen::Vector3d mag_body_uT = Eigen::Vector3d::Zero();
    Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();
  };
  std::vector<StanceReading> stance_readings;
  Eigen::Quaterniond footfall_attitude = Eigen::Quaterniond::Identity();
};

struct ModuleOutput {
  bool has_heading = false;
  double heading_rad = 0.0;            // true north, compass
  double variance_rad2 = 0.0;
  bool disturbed = false;
  bool calibrating = false;            // no calibration yet
  bool rejected = false;               // the filter's innovation gate refused the reading
  bool calibrated_now = false;         // a background fit was accepted at this footfall
  std::string status;
  std::vector<std::pair<std::string, double>> values;
};

struct ModuleStatistics {
  std::uint64_t footfalls = 0;
  std::uint64_t measurements = 0;      // footfalls with a calibrated heading
  std::uint64_t flagged = 0;
  std::uint64_t updates = 0;           // applied to the filter
  std::uint64_t calibration_attempts = 0;
  std::uint64_t calibrations_accepted = 0;
  std::string last_rejection;          // the gates' reason for the last refused fit
};

class MagnetometerHeadingModule {
 public:
  using Log = std::function<void(bool warning, const std::string&)>;

  // Loads params.calibration_file when set (missing/corrupt/foreign: a warning, uncalibrated).
  MagnetometerHeadingModule(const ModuleParams& params, std::optional<ReferenceField> reference, Log log);

  // Host handover: the fused heading at the next footfall, that footfall's turn included
  // (applied there; the footfall tells whether it is absolute).
  void seed(double heading_rad, double variance_rad2);
  ModuleOutput on_footfall(const ModuleInput& in);

  bool calibrated() const { return calibration_.has_value(); }
  const std::optional<MagnetometerCalibration>& calibration() const { return calibration_; }
  const ModuleStatistics& statistics() const { return stats_; }
  // One line of flag and calibration statistics for the end of a run.
  std::string summary() const;
  const DisturbanceDetector& detector() const { return detector_; }
  const HeadingKalmanFilter& filter() const { return filter_; }
  double declination_rad() const { return declination_rad_; }
  const ModuleParams& params() const { return p_; }

 private:
  // levelled_input: c was fitted to tilt-compensated vectors (pdrnav calibrate), so it applies
  // after levelling; else before (the background fit).
  void use_calibration(const MagnetometerCalibration& c, bool levelled_input);
  void try_background_calibration(double t);
  // The corrected field at the footfall, levelled (x forward, z up), less the levelling offset.
  Eigen::Vector3d levelled_field(const ModuleInput& in) const;
  // The same before the offset: from the stance's readings when the host passes them, else
  // from the stance mean and the accelerometer tilt.
  Eigen::Vector3d levelled_stance(const ModuleInput& in) const;
  // A footfall's readings for the background calibration: the stance's own readings when the
  // host passes them, else the stance mean.
  std::vector<TurnReading> calibration_readings(const ModuleInput& in,
                                               const std::optional<Eigen::Vector3d>& stance_mean) const;
  // The levelling offset of the turn just fitted, with the calibration now in use.
  void fit_levelling_offset(const std::vector<TurnPoint>& turn);
  Eigen::Vector3d corrected_levelled(const Eigen::Vector3d& m_body, const Tilt& tilt) const;
  void fit_reference(MagnetometerCalibration& c) const;

  ModuleParams p_;
  std::optional<ReferenceField> reference_;
  Log log_;
  double declination_rad_ = 0.0;
  std::optional<MagnetometerCalibration> calibration_;
  bool calibration_levelled_ = false;
  CalibrationTurnDetector turns_;
  DisturbanceDetector detector_;
  HeadingKalmanFilter filter_;
  LevellingOffset levelling_;
  std::optional<std::pair<double, double>> pending_seed_;
  bool calibrated_now_ = false;
  double last_update_t_ = std::numeric_limits<double>::quiet_NaN();  // last reading the filter took
  double last_rest_t_ = std::numeric_limits<double>::quiet_NaN();    // the PDR's last rest (or start)
  ModuleStatistics stats_;
};

}  // namespace pdrnav::magnetometer
