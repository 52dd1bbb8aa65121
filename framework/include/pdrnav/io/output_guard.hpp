#pragma once
// Refuses a command whose output would destroy one of its inputs or another output before
// anything is opened for writing: `run --input w.csv.gz --output w.csv.gz` would otherwise
// replace a recording with its own track. Files are compared by device and inode, so a
// different spelling, a hard link or a symlink to the same file is caught; outputs that do
// not exist yet are compared by their canonical path. "-" is stdout (two outputs there are
// refused too); an input "-" is stdin, compared as the file it is redirected from, if any;
// "" is "not given" and ignored.
#include <string>
#include <vector>

namespace pdrnav {

class OutputGuard {
 public:
  // role: how the user named it, e.g. "--input", "--config".
  OutputGuard& input(std::string role, std::string path);
  OutputGuard& output(std::string role, std::string path);
  // Throws InputError "OUTPUT: --output is the same file as --input (INPUT): refusing to
  // overwrite it" on the first overlap.
  void check() const;

 private:
  struct Use {
    std::string role, path;
  };
  std::vector<Use> inputs_, outputs_;
};

}  // namespace pdrnav
