#pragma once
// Acceptance checks of a calibration, ArduPilot-style: every rejection says why.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "pdrnav/magnetometer/magnetometer_calibration.hpp"

namespace pdrnav::magnetometer {

struct CalibrationGateParameters {
  std::size_t min_points = 50;
  double max_azimuth_gap_deg = 30.0;       // the turn must cover 360 deg
  // Compared with the residuals' robust RMS (1.4826 MAD) of either step: outliers are the
  // outlier gate's business, and the inliers' own RMS is bounded by the Huber threshold.
  double max_residual_rms_uT = 1.0;
  double max_outlier_fraction = 0.35;
  bool require_convergence = true;
  // Horizontal field magnitude: against the reference when known (IGRF horizontal
  // intensity), else a plausible Earth range.
  std::optional<double> reference_horizontal_uT;
  double max_radius_deviation_fraction = 0.15;
  double min_field_radius_uT = 5.0;
  double max_field_radius_uT = 45.0;
  // Conditioning.
  double max_axis_ratio = 1.5;             // soft iron worse than this is not believable
  double min_in_plane_ratio = 0.5;         // points must span the plane, not a line
  double max_misalignment_deg = 15.0;
  double max_hard_iron_uT = 150.0;
};

enum class Gate {
  kPointCount,
  kConvergence,
  kCoverage,
  kResidual,
  kOutliers,
  kFieldRadius,
  kAxisRatio,
  kPlaneSpan,
  kMisalignment,
  kHardIron,
};

const char* gate_name(Gate gate);

struct GateFailure {
  Gate gate;
  std::string reason;
};

struct GateVerdict {
  std::vector<GateFailure> failures;
  bool accepted() const { return failures.empty(); }
  bool failed(Gate gate) const;
  std::string summary() const;  // "accepted" or "; "-joined reasons
};

GateVerdict check_calibration(const MagnetometerCalibration& calibration,
                              const CalibrationGateParameters& params = {});

}  // namespace pdrnav::magnetometer
