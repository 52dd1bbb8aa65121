#pragma once
// Sensor profiles from YAML text in tests: the profile, or the ConfigError its loader throws.
#include <string>

#include "pdrnav/common/error.hpp"
#include "pdrnav/config/config_node.hpp"
#include "pdrnav/io/sensor_profile.hpp"

namespace pdrnav::testing {

inline SensorProfile parse_profile(const std::string& yaml) {
  return SensorProfile::from_config(ConfigNode::parse(yaml, "p.yaml"));
}

// The ConfigError message for `yaml`, or "" if it loads.
inline std::string profile_error(const std::string& yaml) {
  try {
    parse_profile(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace pdrnav::testing
