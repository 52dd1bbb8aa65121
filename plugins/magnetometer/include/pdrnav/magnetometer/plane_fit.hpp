#pragma once
// Step 1 of the calibration (paper 3.2, Eqs. 2-5): the field vectors of a level full turn lie
// on a plane tilted by the magnetometer's misalignment; fit it and find the rotation that
// makes its normal the body z axis.
#include <span>
#include <vector>

#include <Eigen/Core>

namespace pdrnav::magnetometer {

struct PlaneFitOptions {
  double noise_uT = 0.3;         // expected per-axis noise: sets the Huber threshold
  double huber_k = 1.345;        // Huber threshold = huber_k * noise_uT (95 % efficiency)
  int max_iterations = 30;       // IRLS iterations
  double tolerance_rad = 1e-9;   // stop when the normal moves less than this
};

struct PlaneFit {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, normal.z() >= 0 (Eq. 3)
  double offset_uT = 0.0;                             // normal . p + offset = 0 (Eq. 2's d)
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // takes normal to +z (Eqs. 4-5)
  double tilt_rad = 0.0;                              // Eq. 5's angle
  double rms_uT = 0.0;              // RMS point-plane distance of the points with weight 1
  double robust_sigma_uT = 0.0;     // 1.4826 * median |distance|: the noise, blind to outliers
  double in_plane_ratio = 0.0;      // sqrt(lambda_mid / lambda_max): 1 for a circle, 0 for a line
  double flatness_ratio = 0.0;      // sqrt(lambda_min / lambda_mid): ~0 for a true plane
  std::vector<double> weights;      // final Huber weight of each point, in (0, 1]
  int iterations = 0;
};

class PlaneFitter {
 public:
  explicit PlaneFitter(const PlaneFitOptions& options = {}) : o_(options) {}
  // Needs at least 3 points; throws std::invalid_argument otherwise.
  PlaneFit fit(std::span<const Eigen::Vector3d> points_uT) const;

 private:
  PlaneFitOptions o_;
};

// The rotation of Eqs. 4-5 for a unit normal: about r = n x z by arccos(n_z).
Eigen::Matrix3d rotation_normal_to_z(const Eigen::Vector3d& unit_normal);

}  // namespace pdrnav::magnetometer
