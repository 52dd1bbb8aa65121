#include "pdrnav/track/track_builder.hpp"

#include "pdrnav/sdk/angles.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

namespace pdrnav {

const TrackPoint& TrackBuilder::add(const Footfall& f, double heading_correction_rad, double heading_variance,
                                    const std::string& source, const std::string& context,
                                    bool absolute_heading) {
  const Eigen::Vector3d previous = started_ ? point_.position : Eigen::Vector3d::Zero();
  Eigen::Vector3d step = absolute_heading ? Eigen::Vector3d(f.step - f.rest_position_correction) : f.step;
  Eigen::Vector3d velocity = f.velocity;
  if (heading_correction_rad != 0.0) {
    // A clockwise heading correction is a negative rotation about the ENU up axis.
    const Eigen::Matrix3d r = Eigen::AngleAxisd(-heading_correction_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    step = r * step;
    velocity = r * velocity;
  }
  point_.index = f.index;
  point_.t = f.t;
  point_.position = previous + step;
  point_.velocity = velocity;
  point_.rolling_height_m = f.rolling_height_m;
  const double mount_yaw = mount_yaw_.add(f);
  point_.mount_yaw_rad = mount_yaw;
  point_.sensor_heading_rad = angles::wrap_two_pi(f.heading_rad + heading_correction_rad);
  point_.heading_rad = angles::wrap_two_pi(point_.sensor_heading_rad + mount_yaw);
  point_.pdr_heading_rad = angles::wrap_two_pi(f.heading_rad + mount_yaw);
  point_.roll_rad = f.accel_roll_rad;
  point_.pitch_rad = f.accel_pitch_rad;
  point_.step_length_m = step.head<2>().norm();
  const Eigen::Matrix2d ph = f.position_covariance.topLeftCorner<2, 2>();
  point_.sigma_horizontal_m = std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(ph, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff()));
  point_.sigma_heading_rad = std::sqrt(std::max(0.0, heading_variance < 0 ? f.heading_variance : heading_variance));
  point_.source = source;
  point_.context = context;
  distance_m_ += point_.step_length_m;
  started_ = true;
  return point_;
}

}  // namespace pdrnav
