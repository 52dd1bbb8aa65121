#include "pdrnav/io/output_guard.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <optional>

#include "pdrnav/common/error.hpp"

namespace pdrnav {

namespace {

struct Identity {
  bool exists = false;
  dev_t dev = 0;
  ino_t ino = 0;
  std::string canonical;  // for a file that does not exist yet

  bool same(const Identity& o) const {
    if (exists != o.exists) return false;
    return exists ? dev == o.dev && ino == o.ino : canonical == o.canonical;
  }
};

Identity identify(const std::string& path) {
  Identity id;
  struct stat st {};
  if (path == "-") {
    id.canonical.push_back('-');  // not = "-": GCC 12 warns falsely (-Wrestrict, PR 105329)
  } else if (::stat(path.c_str(), &st) == 0) {
    id.exists = true;
    id.dev = st.st_dev;
    id.ino = st.st_ino;
  } else {
    std::error_code ec;
    const std::filesystem::path c = std::filesystem::weakly_canonical(path, ec);
    id.canonical = ec ? path : c.string();
  }
  return id;
}

}  // namespace

OutputGuard& OutputGuard::input(std::string role, std::string path) {
  // stdin redirected from a file (`--input - < track.csv`) is that file; a pipe or a
  // terminal can be no output's file.
  if (path == "-") {
    struct stat st {};
    if (::fstat(STDIN_FILENO, &st) != 0 || !S_ISREG(st.st_mode)) return *this;
    path = "/dev/stdin";
  }
  if (!path.empty()) inputs_.push_back({std::move(role), std::move(path)});
  return *this;
}

OutputGuard& OutputGuard::output(std::string role, std::string path) {
  if (!path.empty()) outputs_.push_back({std::move(role), std::move(path)});
  return *this;
}

void OutputGuard::check() const {
  std::vector<Identity> outs;
  for (const auto& o : outputs_) outs.push_back(identify(o.path));
  for (std::size_t i = 0; i < outputs_.size(); ++i) {
    for (const auto& in : inputs_)
      if (outs[i].same(identify(in.path)))
        throw InputError(outputs_[i].path, 0,
                         outputs_[i].role + " is the same file as " + in.role + " (" + in.path +
                             "): refusing to overwrite it");
    for (std::size_t j = 0; j < i; ++j)
      if (outs[i].same(outs[j]))
        throw InputError(outputs_[i].path, 0,
                         outputs_[i].role + " is the same file as " + outputs_[j].role + " (" + outputs_[j].path +
                             "): each output needs its own file");
  }
}

}  // namespace pdrnav
