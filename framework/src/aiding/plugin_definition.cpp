#include "pdrnav/aiding/plugin_definition.hpp"

#include <algorithm>
#include <vector>

#include "pdrnav/aiding/isolated_plugin_process.hpp"

namespace pdrnav {

namespace fs = std::filesystem;

namespace {

bool valid_instance_name(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
          c == '.'))
      return false;
  return true;
}

}  // namespace

PluginDefinition read_plugin_definition(const ConfigNode& def) {
  PluginDefinition d(def);
  d.type = def.text("type", "");
  // `type: null` is YAML's null, not the plugin "null": say so instead of "needs a type".
  const auto keys = def.keys();
  if (d.type.empty() && std::find(keys.begin(), keys.end(), "type") != keys.end())
    def.fail("type", "is empty or YAML null; quote a plugin name that YAML reads as null: type: \"null\"");
  d.library = def.text("library", "");
  d.optional = def.boolean("optional", false);
  d.params = def.find_child("params");
  if (d.params && !d.params->is_map()) def.fail("params", "expected a mapping of the instance's parameters");
  if (def.has("isolation")) d.isolation = def.choice("isolation", "process", {"process", "in-process"});
  const bool has_timeout = def.has("timeout_ms");
  const long timeout_ms = def.integer("timeout_ms", IsolatedPluginProcess::kDefaultTimeout.count(), 1, 3'600'000);
  if (has_timeout) d.timeout = std::chrono::milliseconds(timeout_ms);
  def.reject_unknown_keys();
  if (d.type.empty() && d.library.empty()) def.fail("", "needs a type (plugin name) or a library (file)");
  return d;
}

PluginDefinition read_heading_aid_definition(const ConfigNode& instances, const std::string& name) {
  const ConfigNode def = instances.child(name);
  if (!valid_instance_name(name)) instances.fail(name, "instance names may hold only letters, digits, '_', '-', '.'");
  if (!def.is_map()) instances.fail(name, "expected a mapping with type, library, optional, params");
  return read_plugin_definition(def);
}

fs::path resolve_config_path(const fs::path& base, const std::string& p) {
  const fs::path path(p);
  return path.is_absolute() || base.empty() ? path : base / path;
}

PluginRegistry plugin_registry_for(const std::optional<ConfigNode>& aiding, const fs::path& base) {
  std::vector<fs::path> dirs;
  if (aiding)
    for (const auto& d : aiding->texts("plugin_path")) dirs.push_back(resolve_config_path(base, d));
  return PluginRegistry(PluginSearchPath::standard(dirs));
}

fs::path plugin_file(const PluginDefinition& d, const PluginRegistry& registry, const fs::path& base) {
  return d.library.empty() ? registry.file_for_type(d.type) : resolve_config_path(base, d.library);
}

// The plugins this repository ships: heading aids (plugins/magnetometer, plugins/hde,
// plugins/testing) and the context classifier (plugins/environment). Found by type in pdrnav's
// own plugin directories they are built-in and run in-process by default; any other library (a
// plugin_path or $PDRNAV_PLUGIN_PATH copy, an explicit `library:`, a third-party plugin
// installed next to them) runs in a child process.
bool shipped_plugin_type(const std::string& type, std::uint32_t kind) {
  if (kind == PDRNAV_KIND_CONTEXT_CLASSIFIER) return type == "environment";
  return type == "magnetometer" || type == "hde" || type == "null" || type == "fixed-offset";
}

bool runs_isolated(const PluginDefinition& d, const PluginRegistry& registry, const fs::path& base,
                   std::uint32_t kind) {
  const fs::path file = plugin_file(d, registry, base);
  const bool builtin =
      d.library.empty() && shipped_plugin_type(d.type, kind) && PluginSearchPath::in_builtin_directory(file);
  const bool isolate = d.isolation.empty() ? !builtin : d.isolation == "process";
  if (d.timeout && !isolate)
    d.node.fail("timeout_ms", "is the watchdog of an isolated instance; this one runs in-process (isolation: " +
                                  std::string(d.isolation.empty() ? "in-process, the default for a built-in"
                                                                  : d.isolation) +
                                  ")");
  return isolate;
}

}  // namespace pdrnav
