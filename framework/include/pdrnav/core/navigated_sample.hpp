#pragma once
// One sample as the PDR core navigated it: the raw sample, the attitude the strapdown held
// after it, and the detector's decision. The core keeps those of the current stride for the
// heading aids (PdrCore::footfall_samples()), which need the attitude to level a reading
// taken while the foot rolls or turns.
#include <Eigen/Geometry>

#include "pdrnav/core/imu_sample.hpp"

namespace pdrnav {

struct NavigatedSample {
  ImuSample raw;                                                 // as read, not bias-corrected
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body FLU -> ENU after this sample
  bool stance = false;                                           // the detector called it still
};

}  // namespace pdrnav
