#pragma once
// Time from a sample index (a profile's time_unit: samples): t = index / rate_hz. Such a
// column is a clock only if the device samples at a fixed rate; a counter of packets is not
// one (it skips when packets are lost, and says nothing of the time between them).
//
// An index that skips ahead keeps its meaning (the samples in between were lost: the time
// still follows the index) and is counted. One that goes back by more than a few rows
// wrapped or restarted: a counter that wraps at a power of two (8, 16, 32 bits...) goes on
// across the wrap, counting any samples lost in it; anything else (a restart) goes on one
// sample after the last row, like a clock jump in the TimestampGuard. A step back of a few
// rows is a late row: its time is passed on as it is, for the TimestampGuard to drop.
#include <cstdint>

namespace pdrnav {

struct SampleIndexStats {
  std::uint64_t skips = 0;    // rows after which the index skipped ahead
  std::uint64_t missing = 0;  // indices skipped over
  std::uint64_t wraps = 0;    // went back (wrapped or restarted)
};

class SampleIndexClock {
 public:
  // Rows a late row may be behind the newest (TimestampGuard: a stray row).
  static constexpr double kLateRows = 8.0;

  explicit SampleIndexClock(double rate_hz) : rate_hz_(rate_hz) {}

  // The time of the row with this index (a whole number), s.
  double time_of(double index);
  const SampleIndexStats& stats() const { return stats_; }

 private:
  double rate_hz_;
  bool started_ = false;
  double last_index_ = 0.0;   // newest index as written
  double continued_ = 0.0;    // newest index on the continued (unwrapped) count
  SampleIndexStats stats_;
};

}  // namespace pdrnav
