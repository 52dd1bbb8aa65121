#pragma once
// Streams canonical ImuSamples out of a CSV (or .csv.gz) log through a SensorProfile.
// Constant memory: the file is read in blocks, one row parsed per next().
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
};

class ImuLogReader {
 public:
  ImuLogReader(const std::string& path, SensorProfile profile, ImuLogReaderOptions options = {});
  ~ImuLogReader();
  ImuLogReader(const ImuLogReader&) = delete;
  ImuLogReader& operator=(const ImuLogReader&) = delete;

  // Next sample; false at the end of the file. Throws InputError naming file and line.
  bool next(ImuSample& sample);

  const std::string& path() const;
  std::size_t line() const;             // 1-based line of the last row returned
  bool has_mag() const;                 // the log carries a magnetometer
  // Progress: position in the (compressed) file and its size in bytes.
  std::uint64_t bytes_consumed() const;
  std::uint64_t bytes_total() const;
  const ImuLogReaderStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pdrnav
