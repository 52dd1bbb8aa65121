#pragma once
// Where plugin log lines go: the host (CLI, node) decides; the loader only forwards.
#include <functional>
#include <string>

namespace pdrnav {

enum class PluginLogLevel { trace, debug, info, warning, error };  // PDRNAV_LOG_* order

const char* to_string(PluginLogLevel level);

// Called on the pipeline thread with the instance name and one line. Must not throw (the
// loader drops exceptions from it: they would otherwise cross a C frame).
// An empty sink writes warnings and errors to stderr.
using PluginLogSink =
    std::function<void(PluginLogLevel level, const std::string& instance, const std::string& message)>;

}  // namespace pdrnav
