#pragma once
// A private stream onto the process's stdout, for a track written to "-": while any exists,
// fd 1 itself points at stderr, so whatever else writes to stdout (an in-process plugin's
// printf, a library's diagnostics) lands on stderr and the stream stays pure CSV. The last one
// closed points fd 1 back at the real stdout. Pipeline thread only, like the writers.
#include <cstdio>

namespace pdrnav {

class PrivateStdout {
 public:
  PrivateStdout();
  ~PrivateStdout();
  PrivateStdout(const PrivateStdout&) = delete;
  PrivateStdout& operator=(const PrivateStdout&) = delete;

  // The real stdout (plain stdout when fd 1 could not be duplicated).
  std::FILE* stream() const { return file_; }
  // Flushes and closes the stream and, if this was the last one, restores fd 1. Returns false
  // when the flush failed (errno set).
  bool close();

 private:
  std::FILE* file_ = nullptr;
  bool diverted_ = false;
};

}  // namespace pdrnav
