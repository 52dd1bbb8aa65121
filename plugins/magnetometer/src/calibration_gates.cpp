#include "pdrnav/magnetometer/calibration_gates.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace pdrnav::magnetometer {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

template <typename... Args>
std::string str(const Args&... args) {
  std::ostringstream os;
  os.precision(3);
  (os << ... << args);
  return os.str();
}

}  // namespace

const char* gate_name(Gate g) {
  switch (g) {
    case Gate::kPointCount: return "point_count";
    case Gate::kConvergence: return "convergence";
    case Gate::kCoverage: return "coverage";
    case Gate::kResidual: return "residual";
    case Gate::kOutliers: return "outliers";
    case Gate::kFieldRadius: return "field_radius";
    case Gate::kAxisRatio: return "axis_ratio";
    case Gate::kPlaneSpan: return "plane_span";
    case Gate::kMisalignment: return "misalignment";
    case Gate::kHardIron: return "hard_iron";
  }
  return "unknown";
}

bool GateVerdict::failed(Gate g) const {
  for (const auto& f : failures)
    if (f.gate == g) return true;
  return false;
}

std::string GateVerdict::summary() const {
  if (failures.empty()) return "accepted";
  std::string s;
  for (const auto& f : failures) s += (s.empty() ? "" : "; ") + std::string(gate_name(f.gate)) + ": " + f.reason;
  return s;
}

GateVerdict check_calibration(const MagnetometerCalibration& c, const CalibrationGateParameters& p) {
  GateVerdict v;
  const FitStatistics& st = c.stats;
  auto fail = [&](Gate g, std::string reason) { v.failures.push_back({g, std::move(reason)}); };

  if (st.points < p.min_points) fail(Gate::kPointCount, str(st.points, " points, need ", p.min_points));
  if (p.require_convergence && !st.converged) fail(Gate::kConvergence, "the robust ellipse fit did not converge");
  const double gap_deg = st.max_azimuth_gap_rad / kDeg;
  if (gap_deg > p.max_azimuth_gap_deg)
    fail(Gate::kCoverage, str("largest heading gap ", gap_deg, " deg > ", p.max_azimuth_gap_deg,
                              " deg: the turn does not cover 360 deg"));
  if (st.ellipse_sigma_uT > p.max_residual_rms_uT)
    fail(Gate::kResidual, str("ellipse residual RMS (robust) ", st.ellipse_sigma_uT, " uT > ", p.max_residual_rms_uT,
                              " uT: noisy or disturbed data"));
  if (st.plane_sigma_uT > p.max_residual_rms_uT)
    fail(Gate::kResidual, str("plane residual RMS (robust) ", st.plane_sigma_uT, " uT > ", p.max_residual_rms_uT,
                              " uT: the turn was not level or the data are disturbed"));
  if (st.outlier_fraction > p.max_outlier_fraction)
    fail(Gate::kOutliers, str("outlier fraction ", st.outlier_fraction, " > ", p.max_outlier_fraction,
                              ": disturbed calibration site"));
  const double r = c.field_radius_uT;
  if (p.reference_horizontal_uT) {
    const double ref = *p.reference_horizontal_uT;
    const double dev = std::abs(r - ref) / ref;
    if (dev > p.max_radius_deviation_fraction)
      fail(Gate::kFieldRadius, str("field radius ", r, " uT is ", 100.0 * dev, " % from the reference ", ref,
                                   " uT (limit ", 100.0 * p.max_radius_deviation_fraction, " %)"));
  } else if (r < p.min_field_radius_uT || r > p.max_field_radius_uT) {
    fail(Gate::kFieldRadius, str("field radius ", r, " uT outside the plausible Earth range [", p.min_field_radius_uT,
                                 ", ", p.max_field_radius_uT, "] uT"));
  }
  if (st.axis_ratio > p.max_axis_ratio)
    fail(Gate::kAxisRatio, str("ellipse axis ratio ", st.axis_ratio, " > ", p.max_axis_ratio,
                               ": soft iron too strong or an ill-conditioned fit"));
  if (st.in_plane_ratio < p.min_in_plane_ratio)
    fail(Gate::kPlaneSpan, str("points span the plane with ratio ", st.in_plane_ratio, " < ", p.min_in_plane_ratio,
                               ": the plane fit is ill-conditioned"));
  const double mis_deg = st.misalignment_rad / kDeg;
  if (mis_deg > p.max_misalignment_deg)
    fail(Gate::kMisalignment, str("misalignment ", mis_deg, " deg > ", p.max_misalignment_deg,
                                  " deg: the turn was not level"));
  const double h = c.hard_iron_uT.norm();
  if (h > p.max_hard_iron_uT)
    fail(Gate::kHardIron, str("hard iron ", h, " uT > ", p.max_hard_iron_uT, " uT"));
  return v;
}

}  // namespace pdrnav::magnetometer
