#pragma once
// An output CSV that people may read while it grows (tail -f) and that survives a later
// error or a killed process: the header and every row ended by end_row() are flushed as they
// are written (durable: also fsync'ed), and close() (also on destruction) flushes the rest. Write
// failures throw InputError naming the file. "-" writes to stdout through a PrivateStdout:
// nothing else the process prints can land in the CSV.
#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>

#include "pdrnav/io/private_stdout.hpp"

namespace pdrnav {

class CsvOutputFile {
 public:
  // "-" writes to stdout. what: the file's role in the open error ("track", "aid log").
  // durable: fsync after every row (a power cut loses at most the row being written).
  CsvOutputFile(const std::string& path, const char* header, const char* what, bool durable = false);
  ~CsvOutputFile();
  CsvOutputFile(const CsvOutputFile&) = delete;
  CsvOutputFile& operator=(const CsvOutputFile&) = delete;

  std::FILE* stream() const { return file_; }
  // After each row: counts and flushes it (a row is a footfall, 1-2 Hz: flushing costs
  // nothing, and a killed process then loses at most the footfall in progress).
  void end_row();
  void flush();
  void close();
  std::size_t rows() const { return rows_; }
  const std::string& path() const { return path_; }

  // A text field as RFC 4180 wants it: quoted (inner quotes doubled) if it holds , " or a newline.
  static std::string quote(const std::string& s);

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  bool owned_ = false;
  bool durable_ = false;
  std::unique_ptr<PrivateStdout> stdout_;
  std::size_t rows_ = 0;
};

}  // namespace pdrnav
