#pragma once
// A one-line progress bar on stderr, drawn only when stderr is a terminal (so logs and pipes
// stay clean) and redrawn at most ten times a second.
#include <chrono>
#include <string>

namespace pdrnav::cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label, bool enabled = true);
  ~ProgressBar();
  void update(double fraction);
  void done();

 private:
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace pdrnav::cli
