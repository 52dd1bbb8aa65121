#pragma once
// One footfall as heuristic drift elimination needs it: plain numbers, no ABI structs (the
// plugin glue, src/hde_plugin.cpp, fills it from pdrnav_footfall). SI; headings compass
// radians, clockwise from north; world frame ENU (docs/conventions.md).
#include <limits>

namespace pdrnav::hde {

struct FootfallInput {
  double t_s = 0.0;
  double dt_s = 0.0;  // since the previous footfall (0 for the first)
  // The stride (position change since the previous footfall) in the PDR's frame, without what
  // the PDR corrected while the walker stood (pdrnav_footfall.rest_position_correction).
  double step_east_m = 0.0;
  double step_north_m = 0.0;
  double pdr_heading_rad = 0.0;           // the PDR's heading (body x), [0, 2pi)
  double pdr_heading_variance_rad2 = 0.0;  // the PDR's own heading variance
  double motion_heading_increment_rad = 0.0;  // clockwise turn of the foot, rest correction excluded
  // What the PDR corrected in its heading while the walker stood (clockwise); 0 otherwise.
  double rest_heading_correction_rad = 0.0;
  bool rest = false;  // the PDR applied a rest correction (heading or position) at this footfall
  // The PDR's estimated gyro bias about the world vertical (up, counter-clockwise, rad/s); NaN
  // when unknown. Its changes change the PDR's own drift rate.
  double pdr_vertical_gyro_bias_rad_s = std::numeric_limits<double>::quiet_NaN();
  // Its variance, (rad/s)^2 (ABI 1.4); NaN when the host does not say.
  double pdr_vertical_gyro_bias_variance = std::numeric_limits<double>::quiet_NaN();
  // The host's fused heading before this footfall's outputs, its variance, and whether an
  // aid's absolute heading has set it (else it is relative to the start).
  double fused_heading_rad = 0.0;
  double fused_heading_variance_rad2 = 0.0;
  bool fused_absolute = false;
  // A calibrated magnetometer's heading at this footfall (compass, of body x like
  // pdr_heading_rad), disturbed or not; NaN when there is none (straight-path mode's relative
  // magnetic measurement, params.magnetometer). Its calibration's number: a new calibration
  // moves every later heading, so the offset is learnt again.
  double mag_heading_rad = std::numeric_limits<double>::quiet_NaN();
  double mag_calibration = 0.0;
  bool mag_disturbed = false;  // that instance flags its output DISTURBED at this footfall
  // The residual drift (dc/dt, rad/s, and its variance) that the aid steering the host
  // corrects, when that aid is one of params.drift_from and says it (values drift_deg_h and
  // drift_sigma_deg_h); NaN otherwise. Wherever the filter follows the host (inactive, grid
  // mode still learning, another aid steered), it takes this over with the heading.
  double host_drift_rad_s = std::numeric_limits<double>::quiet_NaN();
  double host_drift_variance = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace pdrnav::hde
