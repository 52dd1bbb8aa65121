#pragma once
// A one-line progress bar on stderr, drawn only when stderr is a terminal (so logs and pipes
// stay clean) and redrawn at most ten times a second, with the time spent and an ETA.
// Log lines printed while it is drawn go through log(): the bar is wiped first and redrawn
// after, so a message never shares a line with it.
#include <chrono>
#include <string>

namespace pdrnav::cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label, bool enabled = true);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void update(double fraction);
  // One line (no newline needed) on stderr, on a line of its own.
  void log(const std::string& line);
  void done();

 private:
  void draw(std::chrono::steady_clock::time_point now);
  void wipe();

  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  double fraction_ = 0.0;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace pdrnav::cli
