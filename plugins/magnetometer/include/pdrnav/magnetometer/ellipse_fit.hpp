#pragma once
// Step 2 of the calibration (paper 3.3-3.4, Eqs. 7-15): the levelled horizontal field of a
// full turn traces a tilted ellipse (hard iron moves its centre, soft iron and cross-coupling
// shape and tilt it). Algebraic least squares of Eq. 11 for a warm start, then a robust
// Ceres refinement with a Huber loss on the Sampson distance, then the SVD of Eq. 14 into the
// correction of Eq. 15.
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace pdrnav::magnetometer {

// 1.4826 * median(|r|): the standard deviation of Gaussian residuals, unmoved by < 50 %
// outliers. Empty input gives 0.
double robust_sigma(std::vector<double> residuals);

}  // namespace pdrnav::magnetometer

namespace pdrnav::magnetometer {

// (p - centre)^T M (p - centre) = 1 (Eqs. 7 and 14), M symmetric positive definite, 1/uT^2.
struct Ellipse {
  Eigen::Vector2d centre_uT = Eigen::Vector2d::Zero();
  Eigen::Matrix2d M = Eigen::Matrix2d::Identity();
  // First-order geometric distance f / |grad f| (uT).
  double sampson_distance(const Eigen::Vector2d& p_uT) const;
};

struct EllipseFitOptions {
  double noise_uT = 0.3;       // expected per-axis noise: sets the Huber threshold
  double huber_k = 1.345;      // Huber threshold = huber_k * noise_uT
  bool robust = true;          // false: plain algebraic fit of Eq. 11 only (as in the paper's 3.3)
  int warm_start_iterations = 4;  // Huber-reweighted algebraic fits before Ceres
  int max_solver_iterations = 50;
};

struct EllipseFit {
  Ellipse algebraic;                  // warm start (Eq. 11, exact centre)
  Ellipse ellipse;                    // final (robust) estimate
  Eigen::Vector2d hard_iron_uT = Eigen::Vector2d::Zero();  // Eq. 12: the centre
  Eigen::Matrix2d axes = Eigen::Matrix2d::Identity();      // columns: semi-axis directions
  Eigen::Vector2d semi_axes_uT = Eigen::Vector2d::Ones();  // lengths, major first
  double radius_uT = 1.0;             // sqrt(major * minor): radius of the equal-area circle
  // Eq. 15 scaled by radius_uT: maps the ellipse onto a circle of radius_uT.
  Eigen::Matrix2d soft_iron_correction = Eigen::Matrix2d::Identity();
  std::vector<double> residuals_uT;   // signed Sampson distance of each point
  std::vector<double> weights;        // Huber weight of each point (paper Fig. 4), in (0, 1]
  double rms_uT = 0.0;                // RMS residual of the points with weight 1
  double robust_sigma_uT = 0.0;       // 1.4826 * median |residual|: the noise, blind to outliers
  int solver_iterations = 0;
  bool converged = false;
  std::string message;                // the solver's report, or why the fit failed
};

class EllipseFitter {
 public:
  explicit EllipseFitter(const EllipseFitOptions& options = {}) : o_(options) {}
  // Needs at least 5 points; throws std::invalid_argument otherwise, std::runtime_error when
  // no ellipse fits (degenerate data).
  EllipseFit fit(std::span<const Eigen::Vector2d> points_uT) const;

 private:
  EllipseFitOptions o_;
};

}  // namespace pdrnav::magnetometer
