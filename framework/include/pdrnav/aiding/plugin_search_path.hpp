#pragma once
// Where plugin libraries are looked for, in order:
//   1. directories given by the caller (aiding.plugin_path, `pdrnav plugins --path`),
//   2. $PDRNAV_PLUGIN_PATH (colon-separated),
//   3. <dir of the running executable>/../<libdir>/pdrnav/plugins (a relocated install),
//      and <dir of libpdrnav.so>/pdrnav/plugins (a program linking the installed library),
//   4. the build tree's plugin dir (running from a build tree),
//   5. the installed <CMAKE_INSTALL_FULL_LIBDIR>/pdrnav/plugins.
// Duplicates are dropped; missing directories are kept (and named when nothing is found).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pdrnav {

class PluginSearchPath {
 public:
  explicit PluginSearchPath(std::vector<std::filesystem::path> directories);
  static PluginSearchPath standard(const std::vector<std::filesystem::path>& first = {});
  // pdrnav's own plugin directories (3. to 5. above), where its built-in plugins live.
  static std::vector<std::filesystem::path> builtin_directories();
  // Whether `file` lies directly in one of builtin_directories() (symlinks resolved).
  static bool in_builtin_directory(const std::filesystem::path& file);

  const std::vector<std::filesystem::path>& directories() const { return dirs_; }
  // "a, b, c" for error messages.
  std::string describe() const;

  // "fixed-offset" -> "pdrnav_fixed_offset.so"
  static std::string library_file_name(const std::string& type);
  // The first directory holding the library of `type`.
  std::optional<std::filesystem::path> find(const std::string& type) const;
  // Every *.so in the directories (sorted within one directory), for listing.
  std::vector<std::filesystem::path> discover() const;

 private:
  std::vector<std::filesystem::path> dirs_;
};

}  // namespace pdrnav
