#pragma once
// One plugin instance's definition as the host reads it: a heading aid (aiding.instances.NAME)
// or the context classifier (contexts.classifier). The host owns type, library, optional,
// isolation and timeout_ms, and the search for the library; `params` is the plugin's own
// subtree, handed over unread. Reading opens no library, so the loader and
// `pdrnav config --print` check a definition by the same rules (schema: heading_aid_loader.hpp).
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>

#include "pdrnav/aiding/plugin_registry.hpp"
#include "pdrnav/config/config_node.hpp"

namespace pdrnav {

struct PluginDefinition {
  explicit PluginDefinition(ConfigNode definition) : node(std::move(definition)) {}

  ConfigNode node;         // the definition's mapping, for errors located there
  std::string type;        // plugin name: pdrnav_<type>.so on the search path
  std::string library;     // an explicit file instead ("" = found by type)
  bool optional = false;   // a load or create failure is a warning, not an error
  std::string isolation;   // "process", "in-process", or "" for the default (runs_isolated)
  std::optional<std::chrono::milliseconds> timeout;  // timeout_ms as written
  std::optional<ConfigNode> params;
};

// Reads and checks a definition (unknown keys, needs a type or a library); throws ConfigError.
PluginDefinition read_plugin_definition(const ConfigNode& definition);
// aiding.instances.NAME: the name and the mapping checked, then read_plugin_definition().
PluginDefinition read_heading_aid_definition(const ConfigNode& instances, const std::string& name);

// Relative paths of a configuration (plugin_path, library) are relative to its directory.
std::filesystem::path resolve_config_path(const std::filesystem::path& base, const std::string& path);
// A deployment's plugin search path: aiding.plugin_path (relative to base), then the standard one.
PluginRegistry plugin_registry_for(const std::optional<ConfigNode>& aiding, const std::filesystem::path& base);

// The library file of a definition (its library, else the one its type finds), unopened.
// Throws PluginError when the type finds none.
std::filesystem::path plugin_file(const PluginDefinition& d, const PluginRegistry& registry,
                                  const std::filesystem::path& base);
// Whether a pdrnav plugin of this kind is called `type` (magnetometer, hde, null, fixed-offset;
// the classifier environment): found by type in pdrnav's own directories it is built-in.
bool shipped_plugin_type(const std::string& type, std::uint32_t kind);
// Whether the instance runs in a child process: as asked, else unless it is built-in (found
// by type in pdrnav's own plugin directories). Throws PluginError (no library of that type),
// ConfigError (a timeout_ms for an in-process instance).
bool runs_isolated(const PluginDefinition& d, const PluginRegistry& registry, const std::filesystem::path& base,
                   std::uint32_t kind);

}  // namespace pdrnav
