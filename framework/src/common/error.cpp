#include "pdrnav/common/error.hpp"

namespace pdrnav {

namespace {
std::string located(const std::string& file, std::size_t line, const std::string& what) {
  return line == 0 ? file + ": " + what : file + ":" + std::to_string(line) + ": " + what;
}
}  // namespace

InputError::InputError(std::string file, std::size_t line, const std::string& what)
    : std::runtime_error(located(file, line, what)), file_(std::move(file)), line_(line) {}

}  // namespace pdrnav
