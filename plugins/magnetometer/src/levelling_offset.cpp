#include "pdrnav/magnetometer/levelling_offset.hpp"

#include <cmath>
#include <cstdio>

#include <Eigen/QR>

namespace pdrnav::magnetometer {

namespace {
constexpr double kGravity = 9.80665;

// The horizontal leak (Z / g) (R db)_h of an accel error db (body) at this tilt, for a
// levelled field c (z up: Z = -c_z).
Eigen::Vector2d leak_uT(const Eigen::Vector3d& c, const Tilt& tilt, const Eigen::Vector3d& db_body) {
  return (-c.z() / kGravity) * level(db_body, tilt).head<2>();
}
}  // namespace

std::string LevellingOffset::fit(const std::vector<LevelledReading>& turn) {
  if (!p_.enabled) return "off";
  if (turn.size() < 3) return "too few readings";
  // Every reading referred to the last one's bias estimate: the filter learns during the turn.
  const Eigen::Vector3d b_end = turn.back().accel_bias_mps2;
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(turn.size());
  double z_sum = 0.0;
  for (const auto& r : turn) {
    pts.push_back(r.field_uT.head<2>() + leak_uT(r.field_uT, r.tilt, r.accel_bias_mps2 - b_end));
    z_sum += -r.field_uT.z();
  }
  const double z_mean = z_sum / static_cast<double>(turn.size());
  // Algebraic circle fit (Kasa): |p|^2 = 2 a.p + k, linear in (a, k).
  Eigen::MatrixXd a(pts.size(), 3);
  Eigen::VectorXd y(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    a.row(static_cast<Eigen::Index>(i)) << 2.0 * pts[i].x(), 2.0 * pts[i].y(), 1.0;
    y(static_cast<Eigen::Index>(i)) = pts[i].squaredNorm();
  }
  const Eigen::Vector3d s = a.colPivHouseholderQr().solve(y);
  const Eigen::Vector2d centre = s.head<2>();
  const double r2 = s.z() + centre.squaredNorm();
  if (!(r2 > 0.0) || !centre.allFinite()) return "no circle";
  const double radius = std::sqrt(r2);
  double ss = 0.0;
  for (const auto& p : pts) ss += std::pow((p - centre).norm() - radius, 2);
  const double rms = std::sqrt(ss / static_cast<double>(pts.size()));
  char why[160];
  if (!(rms <= p_.max_residual_rms_uT)) {
    std::snprintf(why, sizeof why, "circle residual %.2f uT > %.2f uT", rms, p_.max_residual_rms_uT);
    return why;
  }
  if (!(z_mean > 1.0)) return "no vertical field to leak";  // near the magnetic equator
  const Eigen::Vector2d e = centre * kGravity / z_mean;
  if (!(e.norm() <= p_.max_accel_error_mps2)) {
    std::snprintf(why, sizeof why, "offset %.2f uT is an accel error of %.3f m/s^2 > %.3f", centre.norm(), e.norm(),
                  p_.max_accel_error_mps2);
    return why;
  }
  accel_error_ = e;
  bias_at_fit_ = b_end;
  return "";
}

Eigen::Vector2d LevellingOffset::offset_uT(const Eigen::Vector3d& c, const Tilt& tilt,
                                           const Eigen::Vector3d& accel_bias_mps2) const {
  if (!accel_error_) return Eigen::Vector2d::Zero();
  // e(t) = e_fit + (R (b_fit - b(t)))_h, leaked by this reading's own vertical field.
  return (-c.z() / kGravity) * *accel_error_ + leak_uT(c, tilt, bias_at_fit_ - accel_bias_mps2);
}

}  // namespace pdrnav::magnetometer
