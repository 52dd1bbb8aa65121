#pragma once
// The result of the two-step calibration (paper section 3) as a value type, the calibrator
// that produces it from the field vectors of a level full turn, and the heading of Eq. 1 in
// pdrnav's conventions (body FLU; compass heading clockwise from north).
#include <cstddef>
#include <optional>
#include <span>

#include <Eigen/Core>

#include "pdrnav/magnetometer/ellipse_fit.hpp"
#include "pdrnav/magnetometer/plane_fit.hpp"

namespace pdrnav::magnetometer {

struct FitStatistics {
  std::size_t points = 0;
  double plane_rms_uT = 0.0;        // Step 1 residual (inliers)
  double ellipse_rms_uT = 0.0;      // Step 2 residual (inliers)
  double plane_sigma_uT = 0.0;      // robust residual scales (1.4826 MAD) of the two steps
  double ellipse_sigma_uT = 0.0;
  double outlier_fraction = 0.0;    // points whose Huber weight in either step is < 1/3
  double misalignment_rad = 0.0;    // Eq. 5's angle
  double axis_ratio = 1.0;          // ellipse major / minor semi-axis
  double max_azimuth_gap_rad = 0.0; // largest gap in the corrected inliers' azimuths
  double in_plane_ratio = 0.0;      // from Step 1: how well the points span the plane
  int solver_iterations = 0;
  bool converged = false;
  std::size_t footfalls = 0;        // distinct headings the points came from (0: unknown, take points)
};

struct MagnetometerCalibration {
  // Step 1 (Eqs. 4-5): body -> levelled magnetometer frame.
  Eigen::Matrix3d misalignment = Eigen::Matrix3d::Identity();
  // Step 2 (Eqs. 12, 15), in the levelled frame: horizontal offset at the calibration's dip
  // (it includes the vertical field coupled in by soft iron) and the 2x2 correction.
  Eigen::Vector2d hard_iron_uT = Eigen::Vector2d::Zero();
  Eigen::Matrix2d soft_iron_correction = Eigen::Matrix2d::Identity();
  // Subtracted from the levelled z. A horizontal turn cannot tell a vertical hard iron from
  // the vertical field: 0 unless the calibrator was given the reference vertical field.
  double vertical_offset_uT = 0.0;
  double field_radius_uT = 0.0;     // expected corrected horizontal field magnitude
  FitStatistics stats;

  // The calibration's own estimate of its heading error (1-sigma, rad): the robust ellipse
  // residual over the field radius, shrunk by the number of distinct headings it saw (the
  // readings of one stance share their heading). What "better" means when a new fit meets a
  // saved one.
  double heading_sigma_rad() const;
  // Robust spread (1.4826 MAD) of the corrected horizontal magnitude of these body readings
  // about field_radius_uT: how well this calibration explains another turn's data.
  double radial_sigma_uT(std::span<const Eigen::Vector3d> m_body_uT) const;

  // Eq. 15 after Step 1: the corrected field in the body frame (uT). z is only offset, not
  // scaled: a horizontal turn does not observe the vertical soft iron. A constant yaw
  // misalignment of the magnetometer is not observable either and stays in the heading.
  Eigen::Vector3d apply(const Eigen::Vector3d& m_body_uT) const;
};

struct CalibratorOptions {
  PlaneFitOptions plane;
  EllipseFitOptions ellipse;
  // Body-up component of the reference field (e.g. IGRF's -D), uT; fixes vertical_offset_uT.
  std::optional<double> reference_vertical_uT;
};

struct CalibrationResult {
  MagnetometerCalibration calibration;
  PlaneFit plane;
  EllipseFit ellipse;
};

class MagnetometerCalibrator {
 public:
  explicit MagnetometerCalibrator(const CalibratorOptions& options = {}) : o_(options) {}
  // Raw magnetometer vectors (body FLU, uT) of a level full turn. Throws like the fitters.
  CalibrationResult calibrate(std::span<const Eigen::Vector3d> m_body_uT) const;

 private:
  CalibratorOptions o_;
};

struct Tilt {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
};

// Roll and pitch (ZYX, R = Rz(yaw) Ry(pitch) Rx(roll)) from the specific force at rest, e.g.
// the stance mean at a footfall.
Tilt tilt_from_specific_force(const Eigen::Vector3d& f_body);

// Ry(pitch) Rx(roll) m: a body vector in the level frame that keeps the body's yaw (x forward
// and y left, horizontal; z up). m_body = R^T B with R = Rz Ry Rx, so this is Rz^T B.
Eigen::Vector3d level(const Eigen::Vector3d& m_body, const Tilt& tilt);

// Eq. 1 for a levelled field (x forward, y left): heading = atan2(m_y, m_x), clockwise from
// magnetic north, in [0, 2 pi). The paper's -atan2(H_y, H_x) is the same with y to the right.
double level_heading_rad(const Eigen::Vector2d& level_field_uT);

// Tilt-compensated magnetic heading of a corrected body-frame field: levels it with
// Ry(pitch) Rx(roll), then Eq. 1. Add the declination for a true heading.
double heading_rad(const Eigen::Vector3d& corrected_body_uT, const Tilt& tilt);

}  // namespace pdrnav::magnetometer
