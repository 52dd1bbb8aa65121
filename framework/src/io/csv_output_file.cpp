#include "pdrnav/io/csv_output_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "pdrnav/common/error.hpp"

namespace pdrnav {

CsvOutputFile::CsvOutputFile(const std::string& path, const char* header, const char* what, bool durable)
    : path_(path), durable_(durable) {
  if (path == "-") {
    stdout_ = std::make_unique<PrivateStdout>();
    file_ = stdout_->stream();
  } else {
    file_ = std::fopen(path.c_str(), "w");
    owned_ = true;
    if (!file_) throw InputError(path, 0, std::string("cannot write ") + what + ": " + std::strerror(errno));
  }
  std::fprintf(file_, "%s\n", header);
  flush();
}

CsvOutputFile::~CsvOutputFile() {
  try {
    close();
  } catch (...) {
    // Destructors must not throw; close() already reported what it could.
  }
}

void CsvOutputFile::end_row() {
  ++rows_;
  flush();
}

void CsvOutputFile::flush() {
  if (!file_) return;
  if (std::fflush(file_) != 0) throw InputError(path_, 0, std::string("write failed: ") + std::strerror(errno));
  // A pipe or a terminal cannot be synced (EINVAL): durable means "as far as a file goes".
  if (durable_ && ::fsync(::fileno(file_)) != 0 && errno != EINVAL && errno != EROFS && errno != ENOTSUP)
    throw InputError(path_, 0, std::string("fsync failed: ") + std::strerror(errno));
}

void CsvOutputFile::close() {
  if (!file_) return;
  std::FILE* f = file_;
  file_ = nullptr;
  const bool failed = stdout_ ? !stdout_->close() : std::fflush(f) != 0 || (owned_ && std::fclose(f) != 0);
  if (failed) throw InputError(path_, 0, std::string("write failed: ") + std::strerror(errno));
}

std::string CsvOutputFile::quote(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace pdrnav
