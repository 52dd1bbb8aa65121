#pragma once
// Coarse alignment at rest: roll and pitch from the mean specific force (gravity points up in
// the specific force), the initial gyro bias from the mean rate. Heading is not observable
// from an IMU at rest; it is set from the configured initial heading.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "pdrnav/core/imu_sample.hpp"
#include "pdrnav/core/pdr_parameters.hpp"

namespace pdrnav {

struct AlignmentResult {
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  double gravity_mps2 = 0.0;   // |mean f| over the rest period
  double nominal_dt_s = 0.0;   // median sample interval over the rest period
  double t_end = 0.0;
};

// Roll and pitch (ZYX Euler) of a body at rest reading specific force f.
void tilt_from_specific_force(const Eigen::Vector3d& f, double& roll, double& pitch);
// Body->ENU quaternion from ZYX Euler angles (yaw measured counter-clockwise from east).
Eigen::Quaterniond quaternion_from_euler(double roll, double pitch, double yaw_enu);

class InitialAlignment {
 public:
  explicit InitialAlignment(const AlignmentParameters& params, double nominal_gravity_mps2);

  // Feeds one sample; true once `duration_s` of continuous stillness has been seen.
  bool push(const ImuSample& s);
  AlignmentResult result() const;
  std::size_t restarts() const { return restarts_; }

 private:
  void restart();

  AlignmentParameters params_;
  double gravity_;
  std::vector<ImuSample> window_;
  std::size_t restarts_ = 0;
};

}  // namespace pdrnav
