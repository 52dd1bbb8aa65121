#pragma once
// An output CSV that people may read while it grows (tail -f) and that survives a later
// error: the header goes out at once, rows are flushed every few, and close() (also on
// destruction) flushes the rest. Write failures throw InputError naming the file.
#include <cstddef>
#include <cstdio>
#include <string>

namespace pdrnav {

class CsvOutputFile {
 public:
  // "-" writes to stdout. what: the file's role in the open error ("track", "aid log").
  CsvOutputFile(const std::string& path, const char* header, const char* what);
  ~CsvOutputFile();
  CsvOutputFile(const CsvOutputFile&) = delete;
  CsvOutputFile& operator=(const CsvOutputFile&) = delete;

  std::FILE* stream() const { return file_; }
  // After each row: counts it and flushes every 16 rows (a footfall is about once a second).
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
  std::size_t rows_ = 0;
};

}  // namespace pdrnav
