#pragma once
// Finds and opens plugin libraries over a search path, and hands out one shared
// PluginLibrary per file: two instances of one plugin share one dlopen handle, which lives
// until the last of them is destroyed (the registry itself holds only weak references, so
// it may go first).
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pdrnav/aiding/plugin_library.hpp"
#include "pdrnav/aiding/plugin_search_path.hpp"

namespace pdrnav {

// One discovered file: loaded (library set) or refused (error says why).
struct PluginListing {
  std::filesystem::path path;
  std::shared_ptr<const PluginLibrary> library;
  std::string error;
  std::string shadowed_by;  // an earlier file with the same plugin name wins type lookups
};

class PluginRegistry {
 public:
  explicit PluginRegistry(PluginSearchPath path) : path_(std::move(path)) {}

  const PluginSearchPath& search_path() const { return path_; }

  // The library of a plugin type (pdrnav_<type>.so on the search path); its descriptor name
  // must be `type`. Throws PluginError saying where it looked.
  std::shared_ptr<const PluginLibrary> for_type(const std::string& type);
  // The file for_type() would open, without opening it (an isolated instance opens it in its
  // own process). Throws the same PluginError when there is none.
  std::filesystem::path file_for_type(const std::string& type) const;
  // An explicit library file.
  std::shared_ptr<const PluginLibrary> at(const std::filesystem::path& file);
  // Every *.so on the search path, each loaded or refused.
  std::vector<PluginListing> list();

 private:
  PluginSearchPath path_;
  std::map<std::string, std::weak_ptr<const PluginLibrary>> open_;  // by canonical path
};

}  // namespace pdrnav
