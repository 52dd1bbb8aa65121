#pragma once
// Error types that cross layer boundaries. Every message is one line and says where:
// "FILE:LINE: what" for input files, "FILE:LINE: key.path: what" for configuration.
#include <cstddef>
#include <stdexcept>
#include <string>

namespace pdrnav {

// Bad content in a data file (IMU log, ground truth, track). Line 0 means "the file as a whole".
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::size_t line, const std::string& what);
  const std::string& file() const noexcept { return file_; }
  std::size_t line() const noexcept { return line_; }

 private:
  std::string file_;
  std::size_t line_;
};

// A configuration value that is missing, unknown, of the wrong type or out of range.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pdrnav
