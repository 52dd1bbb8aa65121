#include "pdrnav/magnetometer/magnetometer_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "pdrnav/sdk/angles.hpp"

namespace pdrnav::magnetometer {

namespace {

using angles::kTwoPi;
using angles::wrap_two_pi;
// Huber weight below which a point counts as an outlier: residual > 3 thresholds (~4 sigma).
constexpr double kOutlierWeight = 1.0 / 3.0;

// Largest gap between consecutive azimuths on the circle (2 pi when there are none).
double max_gap(std::vector<double>& az) {
  if (az.empty()) return kTwoPi;
  std::sort(az.begin(), az.end());
  double gap = kTwoPi - (az.back() - az.front());
  for (std::size_t i = 1; i < az.size(); ++i) gap = std::max(gap, az[i] - az[i - 1]);
  return gap;
}

}  // namespace

Eigen::Vector3d MagnetometerCalibration::apply(const Eigen::Vector3d& m) const {
  const Eigen::Vector3d l = misalignment * m;  // Step 1
  const Eigen::Vector2d h = soft_iron_correction * (l.head<2>() - hard_iron_uT);  // Eq. 15
  return {h.x(), h.y(), l.z() - vertical_offset_uT};
}

double MagnetometerCalibration::heading_sigma_rad() const {
  const double n = static_cast<double>(stats.footfalls > 0 ? stats.footfalls : stats.points);
  if (!(field_radius_uT > 0.0) || n < 1.0) return std::numeric_limits<double>::infinity();
  // A circle fit through n headings: the centre (hard iron), which sets the heading error,
  // is known to about sigma sqrt(2 / n).
  return stats.ellipse_sigma_uT / field_radius_uT * std::sqrt(2.0 / n);
}

double MagnetometerCalibration::radial_sigma_uT(std::span<const Eigen::Vector3d> m) const {
  std::vector<double> e;
  e.reserve(m.size());
  for (const auto& v : m) e.push_back(apply(v).head<2>().norm() - field_radius_uT);
  if (e.empty()) return std::numeric_limits<double>::infinity();
  auto mid = e.begin() + static_cast<std::ptrdiff_t>(e.size() / 2);
  std::nth_element(e.begin(), mid, e.end());
  const double med = *mid;
  for (auto& x : e) x = std::abs(x - med);
  std::nth_element(e.begin(), mid, e.end());
  // About a zero median: a calibration whose radius is off is off.
  return 1.4826 * *mid + std::abs(med);
}

CalibrationResult MagnetometerCalibrator::calibrate(std::span<const Eigen::Vector3d> m) const {
  CalibrationResult r;
  r.plane = PlaneFitter(o_.plane).fit(m);
  const std::size_t n = m.size();
  std::vector<Eigen::Vector2d> xy(n);
  double zsum = 0.0, wsum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d l = r.plane.rotation * m[i];
    xy[i] = l.head<2>();
    zsum += r.plane.weights[i] * l.z();
    wsum += r.plane.weights[i];
  }
  r.ellipse = EllipseFitter(o_.ellipse).fit(xy);

  MagnetometerCalibration& c = r.calibration;
  c.misalignment = r.plane.rotation;
  c.hard_iron_uT = r.ellipse.hard_iron_uT;
  c.soft_iron_correction = r.ellipse.soft_iron_correction;
  c.field_radius_uT = r.ellipse.radius_uT;
  // The levelled z of the turn is (vertical field + vertical hard iron); only a reference
  // vertical field separates them.
  if (o_.reference_vertical_uT) c.vertical_offset_uT = zsum / wsum - *o_.reference_vertical_uT;

  FitStatistics& st = c.stats;
  st.points = n;
  st.plane_rms_uT = r.plane.rms_uT;
  st.ellipse_rms_uT = r.ellipse.rms_uT;
  st.plane_sigma_uT = r.plane.robust_sigma_uT;
  st.ellipse_sigma_uT = r.ellipse.robust_sigma_uT;
  st.misalignment_rad = r.plane.tilt_rad;
  st.axis_ratio = r.ellipse.semi_axes_uT(0) / r.ellipse.semi_axes_uT(1);
  st.in_plane_ratio = r.plane.in_plane_ratio;
  st.solver_iterations = r.ellipse.solver_iterations;
  st.converged = r.ellipse.converged;
  std::vector<double> az;
  az.reserve(n);
  std::size_t outliers = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (r.plane.weights[i] < kOutlierWeight || r.ellipse.weights[i] < kOutlierWeight) {
      ++outliers;
      continue;
    }
    const Eigen::Vector2d h = c.soft_iron_correction * (xy[i] - c.hard_iron_uT);
    az.push_back(std::atan2(h.y(), h.x()) + std::numbers::pi);
  }
  st.outlier_fraction = n ? static_cast<double>(outliers) / static_cast<double>(n) : 0.0;
  st.max_azimuth_gap_rad = max_gap(az);
  return r;
}

Tilt tilt_from_specific_force(const Eigen::Vector3d& f) {
  // At rest f = R^T (0, 0, g): f = g (-sin(pitch), cos(pitch) sin(roll), cos(pitch) cos(roll)).
  return {std::atan2(f.y(), f.z()), std::atan2(-f.x(), std::hypot(f.y(), f.z()))};
}

double level_heading_rad(const Eigen::Vector2d& m) {
  // Eq. 1 with y to the left (FLU): facing north m = (H, 0); facing east m = (0, H).
  return wrap_two_pi(std::atan2(m.y(), m.x()));
}

Eigen::Vector3d level(const Eigen::Vector3d& m, const Tilt& t) {
  const double cr = std::cos(t.roll_rad), sr = std::sin(t.roll_rad);
  const double cp = std::cos(t.pitch_rad), sp = std::sin(t.pitch_rad);
  const double y = cr * m.y() - sr * m.z();  // undo roll
  const double z = sr * m.y() + cr * m.z();
  return {cp * m.x() + sp * z, y, -sp * m.x() + cp * z};  // then pitch
}

double heading_rad(const Eigen::Vector3d& m, const Tilt& t) { return level_heading_rad(level(m, t).head<2>()); }

}  // namespace pdrnav::magnetometer
