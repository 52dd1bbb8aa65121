#include "pdrnav/aiding/plugin_registry.hpp"

#include <set>

#include "pdrnav/aiding/plugin_error.hpp"

namespace pdrnav {

namespace fs = std::filesystem;

std::shared_ptr<const PluginLibrary> PluginRegistry::at(const fs::path& file) {
  std::error_code ec;
  fs::path key = fs::weakly_canonical(file, ec);
  if (ec) key = file;
  if (auto lib = open_[key.string()].lock()) return lib;
  std::shared_ptr<const PluginLibrary> lib = PluginLibrary::open(file.string());
  open_[key.string()] = lib;
  return lib;
}

fs::path PluginRegistry::file_for_type(const std::string& type) const {
  const auto file = path_.find(type);
  if (!file)
    throw PluginError("no library for plugin type '" + type + "' (" + PluginSearchPath::library_file_name(type) +
                      "; looked in: " + path_.describe() + ")");
  return *file;
}

std::shared_ptr<const PluginLibrary> PluginRegistry::for_type(const std::string& type) {
  const fs::path file = file_for_type(type);
  auto lib = at(file);
  if (lib->info().name != type)
    throw PluginError(file.string() + ": declares plugin '" + lib->info().name + "', expected '" + type + "'");
  return lib;
}

std::vector<PluginListing> PluginRegistry::list() {
  std::vector<PluginListing> out;
  std::map<std::string, fs::path> first_by_name;
  for (const auto& file : path_.discover()) {
    PluginListing entry;
    entry.path = file;
    try {
      entry.library = at(file);
      const auto [it, inserted] = first_by_name.emplace(entry.library->info().name, file);
      if (!inserted) entry.shadowed_by = it->second.string();
    } catch (const PluginError& e) {
      entry.error = e.what();
      // The path already leads the message; keep only the reason.
      const std::string prefix = file.string() + ": ";
      if (entry.error.rfind(prefix, 0) == 0) entry.error = entry.error.substr(prefix.size());
    }
    out.push_back(std::move(entry));
  }
  return out;
}

}  // namespace pdrnav
