#pragma once
// Finds a sensor profile by name ("lord-3dm-gx5-25") or path. Names are looked up as
// <dir>/<name>.yaml in: $PDRNAV_SENSOR_PATH (colon-separated), the "sensors" folder next to
// the run config, the installed share/pdrnav/config/sensors, and the source tree's
// config/sensors (for running from a build tree).
#include <string>

#include "pdrnav/io/sensor_profile.hpp"

namespace pdrnav {

// Returns the path of the profile; throws ConfigError listing where it looked.
std::string locate_sensor_profile(const std::string& name_or_path, const std::string& config_file = "");
// The profile itself: "" or "canonical" is the canonical CSV, anything else is located and loaded.
SensorProfile load_sensor_profile(const std::string& name_or_path, const std::string& config_file = "");

}  // namespace pdrnav
