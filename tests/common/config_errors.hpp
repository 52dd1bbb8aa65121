#pragma once
// Configuration errors in tests: the ConfigError message a load throws, and sensor profiles
// from YAML text.
#include <functional>
#include <string>

#include "pdrnav/common/error.hpp"
#include "pdrnav/config/config_node.hpp"
#include "pdrnav/io/sensor_profile.hpp"

namespace pdrnav::testing {

// The ConfigError message `f` throws, or "" if it throws none.
inline std::string config_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

inline SensorProfile parse_profile(const std::string& yaml) {
  return SensorProfile::from_config(ConfigNode::parse(yaml, "p.yaml"));
}

// The ConfigError message for `yaml`, or "" if it loads.
inline std::string profile_error(const std::string& yaml) {
  return config_error([&] { parse_profile(yaml); });
}

}  // namespace pdrnav::testing
