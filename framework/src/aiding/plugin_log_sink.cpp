#include "pdrnav/aiding/plugin_log_sink.hpp"

namespace pdrnav {

const char* to_string(PluginLogLevel level) {
  switch (level) {
    case PluginLogLevel::trace: return "trace";
    case PluginLogLevel::debug: return "debug";
    case PluginLogLevel::info: return "info";
    case PluginLogLevel::warning: return "warning";
    case PluginLogLevel::error: return "error";
  }
  return "?";
}

}  // namespace pdrnav
