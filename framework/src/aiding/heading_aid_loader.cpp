#include "pdrnav/aiding/heading_aid_loader.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "pdrnav/aiding/isolated_context_classifier.hpp"
#include "pdrnav/aiding/isolated_heading_aid.hpp"
#include "pdrnav/aiding/plugin_definition.hpp"
#include "pdrnav/aiding/plugin_error.hpp"
#include "pdrnav/aiding/plugin_context_classifier.hpp"
#include "pdrnav/aiding/plugin_heading_aid.hpp"
#include "pdrnav/aiding/plugin_registry.hpp"

namespace pdrnav {

namespace fs = std::filesystem;

namespace {

// The library of a definition, of the expected kind; throws PluginError.
std::shared_ptr<const PluginLibrary> library_for(PluginRegistry& registry, const PluginDefinition& d,
                                                 const fs::path& base, std::uint32_t kind) {
  std::shared_ptr<const PluginLibrary> lib = d.library.empty() ? registry.for_type(d.type)
                                                               : registry.at(resolve_config_path(base, d.library));
  if (!d.library.empty() && !d.type.empty() && lib->info().name != d.type)
    throw PluginError(lib->info().path + ": declares plugin '" + lib->info().name + "', but type is '" + d.type + "'");
  if (lib->info().kind != kind) {
    PluginInfo want;
    want.kind = kind;
    throw PluginError(lib->info().path + ": '" + lib->info().name + "' is a " + lib->info().kind_name() +
                      ", not a " + want.kind_name());
  }
  return lib;
}

// Opens the library and creates the instance (PluginHeadingAid, PluginContextClassifier);
// isolated, this runs in the child: everything from dlopen on.
template <class Instance>
std::unique_ptr<Instance> make_instance(PluginRegistry& registry, const PluginDefinition& d, const fs::path& base,
                                        std::uint32_t kind, const std::string& name, PluginLogSink sink,
                                        const std::optional<geo::SiteField>& site, const std::string& file_tag) {
  std::shared_ptr<const PluginLibrary> lib = library_for(registry, d, base, kind);
  auto host = std::make_unique<PluginHostServices>(name, d.params, std::move(sink));
  PluginHostServices& host_ref = *host;
  if (site) host_ref.set_site_field(*site);
  host_ref.set_file_tag(file_tag);
  auto instance = std::make_unique<Instance>(std::move(lib), name, std::move(host));
  host_ref.reject_unknown_params();  // ConfigError: a typo is fatal even when optional
  return instance;
}

// An optional instance that failed: a warning, logged; a required one: the error, located.
void fail_or_warn(const PluginError& located, bool optional, const std::string& instance, PluginLogSink& log,
                  std::vector<std::string>& warnings) {
  if (!optional) throw located;
  warnings.push_back(std::string(located.what()) + " (optional instance: going on without it)");
  if (log) {
    try {
      log(PluginLogLevel::warning, instance, warnings.back());
    } catch (...) {
    }
  }
}

}  // namespace

std::vector<std::unique_ptr<HeadingAid>> load_heading_aids(const ConfigNode& aiding, const std::string& config_file,
                                                           PluginLogSink log, std::vector<std::string>& warnings,
                                                           const std::optional<geo::SiteField>& site,
                                                           const std::string& file_tag) {
  const fs::path base = fs::path(config_file.empty() ? aiding.file() : config_file).parent_path();
  PluginRegistry registry = plugin_registry_for(aiding, base);

  std::vector<std::unique_ptr<HeadingAid>> aids;
  const auto instances = aiding.find_child("instances");
  if (!instances) return aids;
  if (!instances->is_map()) aiding.fail("instances", "expected a mapping of instance name -> definition");

  for (const std::string& name : instances->keys()) {
    const PluginDefinition d = read_heading_aid_definition(*instances, name);

    try {
      auto make = [&](PluginLogSink sink) {
        return make_instance<PluginHeadingAid>(registry, d, base, PDRNAV_KIND_HEADING_AID, name, std::move(sink), site,
                                               file_tag);
      };
      if (runs_isolated(d, registry, base, PDRNAV_KIND_HEADING_AID)) {
        aids.push_back(std::make_unique<IsolatedHeadingAid>(name, make, log,
                                                            d.timeout.value_or(IsolatedPluginProcess::kDefaultTimeout)));
      } else {
        aids.push_back(make(log));
      }
    } catch (const PluginError& e) {
      fail_or_warn(PluginError(name, e.message(), d.node.where()), d.optional, name, log, warnings);
    }
  }
  return aids;
}

std::unique_ptr<ContextClassifier> load_context_classifier(const ConfigNode& def,
                                                           const std::optional<ConfigNode>& aiding,
                                                           const std::string& config_file, PluginLogSink log,
                                                           std::vector<std::string>& warnings,
                                                           const std::optional<geo::SiteField>& site,
                                                           const std::string& file_tag) {
  const fs::path base = fs::path(config_file.empty() ? def.file() : config_file).parent_path();
  const PluginDefinition d = read_plugin_definition(def);
  PluginRegistry registry = plugin_registry_for(aiding, base);
  const std::string name = kClassifierInstanceName;
  try {
    auto make = [&](PluginLogSink sink) {
      return make_instance<PluginContextClassifier>(registry, d, base, PDRNAV_KIND_CONTEXT_CLASSIFIER, name,
                                                    std::move(sink), site, file_tag);
    };
    if (runs_isolated(d, registry, base, PDRNAV_KIND_CONTEXT_CLASSIFIER))
      return std::make_unique<IsolatedContextClassifier>(name, make, log,
                                                         d.timeout.value_or(IsolatedPluginProcess::kDefaultTimeout));
    return make(log);
  } catch (const PluginError& e) {
    // An optional classifier's failure goes to `warnings` only (the caller prints them), as it
    // always did.
    PluginLogSink no_log;
    fail_or_warn(PluginError(name, e.message(), def.where(), "context classifier"), d.optional, name, no_log,
                 warnings);
  }
  return nullptr;
}

std::string tagged_file_path(const std::string& path, const std::string& tag) {
  if (tag.empty() || path.empty()) return path;
  fs::path p(path);
  const std::string ext = p.extension().string();
  return p.replace_filename(p.stem().string() + "." + tag + ext).string();
}

std::vector<std::pair<std::string, std::string>> plugin_file_parameters(const ConfigNode& aiding, const std::string& file_tag) {
  std::vector<std::pair<std::string, std::string>> files;
  const auto instances = aiding.find_child("instances");
  if (!instances || !instances->is_map()) return files;
  for (const std::string& name : instances->keys()) {
    const auto params = instances->child(name).find_child("params");
    if (!params || !params->is_map()) continue;
    for (const std::string& key : params->keys()) {
      if (key.size() < 5 || key.compare(key.size() - 5, 5, "_file") != 0) continue;
      // Only a path: a plugin's own "_file" key may hold anything else, and this must not fail a run.
      const ConfigNode v = params->child(key);
      if (v.is_map() || v.is_sequence() || v.is_null()) continue;
      const std::string value = v.as_text();
      if (value.empty()) continue;
      fs::path p(value);
      if (p.is_relative() && !params->file().empty()) p = fs::path(params->file()).parent_path() / p;
      files.emplace_back(name + "." + key, tagged_file_path(p.lexically_normal().string(), file_tag));
    }
  }
  return files;
}

}  // namespace pdrnav
