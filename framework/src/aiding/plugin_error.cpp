#include "pdrnav/aiding/plugin_error.hpp"

namespace pdrnav {

namespace {
std::string compose(const std::string& instance, const std::string& message, const std::string& location) {
  std::string s = location.empty() ? "" : location + ": ";
  if (!instance.empty()) s += "heading aid '" + instance + "': ";
  return s + message;
}
}  // namespace

PluginError::PluginError(const std::string& instance, const std::string& message, const std::string& location)
    : std::runtime_error(compose(instance, message, location)),
      instance_(instance),
      message_(message) {}

}  // namespace pdrnav
