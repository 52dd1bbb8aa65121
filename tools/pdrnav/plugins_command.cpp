// pdrnav plugins: list the heading-aiding plugins this pdrnav can load, and why others are
// refused (ABI mismatch, missing entry point, ...).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "pdrnav/aiding/plugin_registry.hpp"
#include "pdrnav/common/json_provenance.hpp"

namespace pdrnav::cli {

namespace {

struct PluginsOptions {
  std::vector<std::string> paths;
  bool json = false;
};

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

void print_text(const PluginSearchPath& path, const std::vector<PluginListing>& list) {
  std::printf("host ABI %s; search path: %s\n", PluginLibrary::host_abi().c_str(), path.describe().c_str());
  if (list.empty()) std::printf("no plugin libraries found\n");
  for (const auto& e : list) {
    if (!e.library) {
      std::printf("\nrefused  %s\n         %s\n", e.path.c_str(), e.error.c_str());
      continue;
    }
    const PluginInfo& i = e.library->info();
    std::printf("\n%-16s %s  ABI %u.%u  %s\n", i.name.c_str(), i.version.c_str(), i.abi_major, i.abi_minor,
                i.license.c_str());
    std::printf("  %s\n", i.description.c_str());
    std::printf("  kind:     %s\n", i.kind_name());
    if (i.kind == PDRNAV_KIND_HEADING_AID)
      std::printf("  contexts: %s\n", i.contexts.empty() ? "any" : join(i.contexts, ", ").c_str());
    std::printf("  library:  %s\n", e.path.c_str());
    if (!e.shadowed_by.empty()) std::printf("  shadowed by %s\n", e.shadowed_by.c_str());
  }
}

void print_json(const PluginSearchPath& path, const std::vector<PluginListing>& list) {
  JsonWriter w;
  w.begin_object();
  write_json_provenance(w);
  w.field("command", "plugins").field("host_abi", PluginLibrary::host_abi());
  w.key("search_path").begin_array();
  for (const auto& d : path.directories()) w.value(d.string());
  w.end_array();
  w.key("plugins").begin_array();
  for (const auto& e : list) {
    w.begin_object().field("path", e.path.string()).field("loadable", e.library != nullptr);
    if (e.library) {
      const PluginInfo& i = e.library->info();
      w.field("name", i.name)
          .field("version", i.version)
          .field("kind", i.kind == PDRNAV_KIND_CONTEXT_CLASSIFIER ? "context-classifier" : "heading-aid")
          .field("abi", std::to_string(i.abi_major) + "." + std::to_string(i.abi_minor))
          .field("license", i.license)
          .field("description", i.description);
      w.key("contexts").begin_array();
      for (const auto& c : i.contexts) w.value(c);
      w.end_array();
      if (!e.shadowed_by.empty()) w.field("shadowed_by", e.shadowed_by);
    } else {
      w.field("error", e.error);
    }
    w.end_object();
  }
  w.end_array().end_object();
  std::printf("%s\n", w.str().c_str());
}

}  // namespace

void add_plugins_command(CLI::App& app) {
  auto opt = std::make_shared<PluginsOptions>();
  CLI::App* cmd = app.add_subcommand("plugins", "List the heading-aiding plugins found on the search path");
  cmd->add_option("--path", opt->paths, "Directory to search first (repeatable); then $PDRNAV_PLUGIN_PATH, "
                                        "the build tree and the installed plugin dir");
  cmd->add_flag("--json", opt->json, "Print the list as one JSON object");
  cmd->callback([opt]() {
    std::vector<std::filesystem::path> first(opt->paths.begin(), opt->paths.end());
    PluginRegistry registry(PluginSearchPath::standard(first));
    const auto list = registry.list();
    (opt->json ? print_json : print_text)(registry.search_path(), list);
  });
}

}  // namespace pdrnav::cli
