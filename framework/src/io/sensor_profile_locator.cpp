#include "pdrnav/io/sensor_profile_locator.hpp"

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "pdrnav/common/error.hpp"

namespace pdrnav {

std::string locate_sensor_profile(const std::string& name_or_path, const std::string& config_file) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_regular_file(name_or_path, ec)) return name_or_path;

  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("PDRNAV_SENSOR_PATH")) {
    std::string s = env;
    for (std::size_t start = 0; start <= s.size();) {
      const std::size_t end = std::min(s.find(':', start), s.size());
      if (end > start) dirs.emplace_back(s.substr(start, end - start));
      start = end + 1;
    }
  }
  if (!config_file.empty()) dirs.push_back(fs::path(config_file).parent_path() / "sensors");
  dirs.emplace_back(PDRNAV_INSTALL_CONFIG_DIR "/sensors");
  dirs.emplace_back(PDRNAV_SOURCE_CONFIG_DIR "/sensors");

  std::string looked;
  for (const auto& d : dirs) {
    const fs::path candidate = d / (name_or_path + ".yaml");
    if (fs::is_regular_file(candidate, ec)) return candidate.string();
    looked += (looked.empty() ? "" : ", ") + d.string();
  }
  throw ConfigError("sensor profile '" + name_or_path + "' not found (looked in: " + looked + ")");
}

SensorProfile load_sensor_profile(const std::string& name_or_path, const std::string& config_file) {
  if (name_or_path.empty() || name_or_path == "canonical") return SensorProfile::canonical();
  return SensorProfile::load(locate_sensor_profile(name_or_path, config_file));
}

}  // namespace pdrnav
