#include "pdrnav/aiding/plugin_search_path.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>

namespace pdrnav {

namespace fs = std::filesystem;

PluginSearchPath::PluginSearchPath(std::vector<fs::path> directories) {
  std::vector<fs::path> seen;
  for (auto& d : directories) {
    if (d.empty()) continue;
    std::error_code ec;
    fs::path key = fs::weakly_canonical(d, ec);
    if (ec) key = d;
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
    seen.push_back(key);
    dirs_.push_back(std::move(d));
  }
}

PluginSearchPath PluginSearchPath::standard(const std::vector<fs::path>& first) {
  std::vector<fs::path> dirs = first;
  if (const char* env = std::getenv("PDRNAV_PLUGIN_PATH")) {
    const std::string s = env;
    for (std::size_t start = 0; start <= s.size();) {
      const std::size_t end = std::min(s.find(':', start), s.size());
      if (end > start) dirs.emplace_back(s.substr(start, end - start));
      start = end + 1;
    }
  }
  for (auto& d : builtin_directories()) dirs.push_back(std::move(d));
  return PluginSearchPath(std::move(dirs));
}

std::vector<fs::path> PluginSearchPath::builtin_directories() {
  std::vector<fs::path> dirs;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back(exe.parent_path().parent_path() / PDRNAV_INSTALL_LIBDIR_NAME / "pdrnav" / "plugins");
  // The library's own folder: a program of any name, anywhere, linking an installed libpdrnav.
  static const char anchor = 0;
  Dl_info info{};
  if (dladdr(&anchor, &info) != 0 && info.dli_fname != nullptr)
    dirs.push_back(fs::path(info.dli_fname).parent_path() / "pdrnav" / "plugins");
  dirs.emplace_back(PDRNAV_BUILD_PLUGIN_DIR);
  dirs.emplace_back(PDRNAV_INSTALL_PLUGIN_DIR);
  return dirs;
}

bool PluginSearchPath::in_builtin_directory(const fs::path& file) {
  std::error_code ec;
  const fs::path dir = fs::weakly_canonical(file, ec).parent_path();
  if (ec) return false;
  for (const auto& d : builtin_directories()) {
    std::error_code ec2;
    if (fs::weakly_canonical(d, ec2) == dir && !ec2) return true;
  }
  return false;
}

std::string PluginSearchPath::describe() const {
  std::string out;
  for (const auto& d : dirs_) out += (out.empty() ? "" : ", ") + d.string();
  return out.empty() ? "(no directories)" : out;
}

std::string PluginSearchPath::library_file_name(const std::string& type) {
  std::string name = type;
  std::replace(name.begin(), name.end(), '-', '_');
  return "pdrnav_" + name + ".so";
}

std::optional<fs::path> PluginSearchPath::find(const std::string& type) const {
  const std::string file = library_file_name(type);
  for (const auto& d : dirs_) {
    std::error_code ec;
    const fs::path candidate = d / file;
    if (fs::is_regular_file(candidate, ec)) return candidate;
  }
  return std::nullopt;
}

std::vector<fs::path> PluginSearchPath::discover() const {
  std::vector<fs::path> out;
  for (const auto& d : dirs_) {
    std::error_code ec;
    std::vector<fs::path> here;
    for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec)) {
      std::error_code ec2;
      if (it->path().extension() == ".so" && fs::is_regular_file(it->path(), ec2)) here.push_back(it->path());
    }
    std::sort(here.begin(), here.end());
    out.insert(out.end(), here.begin(), here.end());
  }
  return out;
}

}  // namespace pdrnav
