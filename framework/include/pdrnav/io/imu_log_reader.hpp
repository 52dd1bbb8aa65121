#pragma once
// Streams canonical ImuSamples out of a CSV (or .csv.gz) log through a SensorProfile.
// Constant memory: the file is read in blocks, one row parsed per next(). The log is read
// front to back and never sought or rewound, so "-" (stdin), a pipe or a FIFO works like a
// file, gzip included; a stream can be read once per process.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "pdrnav/core/imu_sample.hpp"
#include "pdrnav/io/sensor_profile.hpp"

namespace pdrnav {

struct ImuLogReaderOptions {
  // false: any bad row throws InputError "FILE:LINE: ...". true: a bad row is skipped and
  // counted (rows_skipped) with its first message kept in first_skip_reason.
  bool skip_bad_rows = false;
  // Bytes asked of the file per read (compressed bytes for gzip). Only tests and fuzzing
  // change it: a tiny block makes every line cross refills. Clamped to [1, 1 MiB]; a line
  // may be up to 1 MiB long whatever the block size.
  std::size_t block_size = std::size_t(1) << 20;
};

struct ImuLogReaderStats {
  std::size_t rows_read = 0;
  std::size_t rows_skipped = 0;
  std::string first_skip_reason;  // "FILE:LINE: what" of the first skipped row
  // time_unit: samples (the time column counts samples): rows after which the index skipped
  // ahead, the indices skipped over (samples lost), and the times it went back, wrapping or
  // restarting (the time then goes on from the last row: sample_index_clock.hpp).
  std::uint64_t index_skips = 0;
  std::uint64_t index_missing = 0;
  std::uint64_t index_wraps = 0;
};

class ImuLogReader {
 public:
  // path "-" reads stdin. Throws InputError "FILE: not a CSV text file (...)" when the first
  // 4 KiB of the content (after gunzip) are binary: a NUL, a control byte, invalid UTF-8.
  ImuLogReader(const std::string& path, SensorProfile profile, ImuLogReaderOptions options = {});
  ~ImuLogReader();
  ImuLogReader(const ImuLogReader&) = delete;
  ImuLogReader& operator=(const ImuLogReader&) = delete;

  // Next sample; false at the end of the file. Throws InputError naming file and line.
  bool next(ImuSample& sample);

  // The name errors give the log: its path, "stdin" for "-".
  const std::string& path() const;
  std::size_t line() const;             // 1-based line of the last row returned
  bool has_mag() const;                 // the log carries a magnetometer
  // Progress: position in the (compressed) file and its size in bytes (0: unknown, a stream).
  std::uint64_t bytes_consumed() const;
  std::uint64_t bytes_total() const;
  const ImuLogReaderStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pdrnav
