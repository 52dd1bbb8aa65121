#pragma once
// Coarse alignment on the first stance: roll and pitch from the mean specific force of the
// first still period (gravity points up in the specific force). Heading is not observable
// from an IMU at rest; it is set from the configured initial heading. The gyro bias starts
// at zero with its prior uncertainty: a foot that has just been put down creeps and
// settles, so the mean rate of the first still period is motion as much as bias; the
// filter learns the bias in the rests that follow (PdrCore).
//
// "Still" is the zero-velocity detector's own test (the SHOE statistic over its window
// against the base threshold), so it holds at any sample rate: a per-sample gyro limit does
// not, as gyro noise grows with the square root of the rate. A rest of duration_s aligns at
// once; a walk that starts in motion aligns at the end of its first still period of at
// least min_stance_s (a walking foot is still for 0.1-0.3 s at every footfall).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "pdrnav/core/imu_sample.hpp"
#include "pdrnav/core/pdr_parameters.hpp"

namespace pdrnav {

struct AlignmentResult {
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();
  double tilt_sigma_rad = 0.0;    // from the scatter of the specific force over the period
  double gravity_mps2 = 0.0;      // |mean f| over the still period
  double nominal_dt_s = 0.0;      // median sample interval
  double t_end = 0.0;             // the last still sample used: navigation starts here
  double t_start = 0.0;
  bool in_motion = false;         // aligned at the end of a stance, not in a rest
  // Samples that arrived after t_end while the detector's window looked ahead: the
  // navigation takes them next, in order (each with the step the clock gave it).
  struct Pending {
    ImuSample sample;
    double dt = 0.0;
  };
  std::vector<Pending> pending;
};

// Roll and pitch (ZYX Euler) of a body at rest reading specific force f.
void tilt_from_specific_force(const Eigen::Vector3d& f, double& roll, double& pitch);
// Body->ENU quaternion from ZYX Euler angles (yaw measured counter-clockwise from east).
Eigen::Quaterniond quaternion_from_euler(double roll, double pitch, double yaw_enu);

class InitialAlignment {
 public:
  InitialAlignment(const AlignmentParameters& alignment, const DetectorParameters& detector,
                   const FilterParameters& filter, double nominal_gravity_mps2);

  // Feeds one sample with the step its clock gave it; true once aligned (see result()).
  bool push(const ImuSample& s, double dt);
  const AlignmentResult& result() const { return result_; }
  // Still periods that were too short or not level (reported as restarts).
  std::size_t restarts() const { return restarts_; }

 private:
  void restart_run();
  void finish(bool in_motion);

  AlignmentParameters params_;
  DetectorParameters detector_;
  FilterParameters filter_;
  double gravity_;
  int window_ = 0;                       // detector window, samples (odd); 0 until the rate is known
  std::vector<AlignmentResult::Pending> ring_;  // the last window's samples, oldest first
  std::vector<Eigen::Vector3d> window_gyro_, window_accel_;  // the ring's, contiguous for shoe_statistic
  std::vector<double> first_dts_;        // to learn the sample rate
  // The current still run (window centres found still).
  std::size_t run_n_ = 0;
  double run_t0_ = 0.0, run_t1_ = 0.0;
  Eigen::Vector3d run_f_ = Eigen::Vector3d::Zero();
  double run_f2_ = 0.0;
  std::vector<double> run_dts_;
  AlignmentResult result_;
  bool aligned_ok_ = false;
  std::size_t restarts_ = 0;
};

}  // namespace pdrnav
