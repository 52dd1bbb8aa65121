#include "pdrnav/aiding/heading_aid_loader.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "pdrnav/aiding/isolated_heading_aid.hpp"
#include "pdrnav/aiding/plugin_error.hpp"
#include "pdrnav/aiding/plugin_heading_aid.hpp"
#include "pdrnav/aiding/plugin_registry.hpp"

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

// The plugins this repository ships (plugins/magnetometer, plugins/testing). Found by type in
// pdrnav's own plugin directories they are built-in and run in-process by default; any other
// library (a plugin_path or $PDRNAV_PLUGIN_PATH copy, an explicit `library:`, a third-party
// plugin installed next to them) runs in a child process.
bool shipped_type(const std::string& type) {
  return type == "magnetometer" || type == "null" || type == "fixed-offset";
}

fs::path resolve(const fs::path& base, const std::string& p) {
  const fs::path path(p);
  return path.is_absolute() || base.empty() ? path : base / path;
}

}  // namespace

std::vector<std::unique_ptr<HeadingAid>> load_heading_aids(const ConfigNode& aiding, const std::string& config_file,
                                                           PluginLogSink log, std::vector<std::string>& warnings,
                                                           const std::optional<geo::SiteField>& site) {
  const fs::path base = fs::path(config_file.empty() ? aiding.file() : config_file).parent_path();

  std::vector<fs::path> dirs;
  for (const auto& d : aiding.texts("plugin_path")) dirs.push_back(resolve(base, d));
  PluginRegistry registry(PluginSearchPath::standard(dirs));

  std::vector<std::unique_ptr<HeadingAid>> aids;
  const auto instances = aiding.find_child("instances");
  if (!instances) return aids;
  if (!instances->is_map()) aiding.fail("instances", "expected a mapping of instance name -> definition");

  for (const std::string& name : instances->keys()) {
    const ConfigNode def = instances->child(name);
    if (!valid_instance_name(name)) instances->fail(name, "instance names may hold only letters, digits, '_', '-', '.'");
    if (!def.is_map()) instances->fail(name, "expected a mapping with type, library, optional, params");
    const std::string type = def.text("type", "");
    // `type: null` is YAML's null, not the plugin "null": say so instead of "needs a type".
    const auto keys = def.keys();
    if (type.empty() && std::find(keys.begin(), keys.end(), "type") != keys.end())
      def.fail("type", "is empty or YAML null; quote a plugin name that YAML reads as null: type: \"null\"");
    const std::string library = def.text("library", "");
    const bool optional = def.boolean("optional", false);
    const std::string isolation =
        def.has("isolation") ? def.choice("isolation", "process", {"process", "in-process"}) : std::string();
    const bool has_timeout = def.has("timeout_ms");
    const std::chrono::milliseconds timeout(
        def.integer("timeout_ms", IsolatedHeadingAid::kDefaultTimeout.count(), 1, 3'600'000));
    std::optional<ConfigNode> params = def.find_child("params");
    if (params && !params->is_map()) def.fail("params", "expected a mapping of the instance's parameters");
    def.reject_unknown_keys();
    if (type.empty() && library.empty()) def.fail("", "needs a type (plugin name) or a library (file)");

    try {
      const fs::path file = library.empty() ? registry.file_for_type(type) : resolve(base, library);
      const bool builtin = library.empty() && shipped_type(type) && PluginSearchPath::in_builtin_directory(file);
      const bool isolate = isolation.empty() ? !builtin : isolation == "process";
      if (has_timeout && !isolate)
        def.fail("timeout_ms", "is the watchdog of an isolated instance; this one runs in-process (isolation: " +
                                   std::string(isolation.empty() ? "in-process, the default for a built-in" : isolation) +
                                   ")");
      // Isolated, this runs in the child (see IsolatedHeadingAid): everything from dlopen on.
      auto make = [&](PluginLogSink sink) {
        std::shared_ptr<const PluginLibrary> lib = library.empty() ? registry.for_type(type) : registry.at(file);
        if (!library.empty() && !type.empty() && lib->info().name != type)
          throw PluginError(lib->info().path + ": declares plugin '" + lib->info().name + "', but type is '" + type +
                            "'");
        auto host = std::make_unique<PluginHostServices>(name, params, std::move(sink));
        PluginHostServices& host_ref = *host;
        if (site) host_ref.set_site_field(*site);
        auto aid = std::make_unique<PluginHeadingAid>(std::move(lib), name, std::move(host));
        host_ref.reject_unknown_params();  // ConfigError: a typo is fatal even when optional
        return aid;
      };
      if (isolate) {
        aids.push_back(std::make_unique<IsolatedHeadingAid>(name, make, log, timeout));
      } else {
        aids.push_back(make(log));
      }
    } catch (const PluginError& e) {
      const PluginError located(name, e.message(), def.where());
      if (!optional) throw located;
      warnings.push_back(std::string(located.what()) + " (optional instance: going on without it)");
      if (log) {
        try {
          log(PluginLogLevel::warning, name, warnings.back());
        } catch (...) {
        }
      }
    }
  }
  return aids;
}

}  // namespace pdrnav
