#pragma once
// Reads a whole IMU log through ImuLogReader and keeps everything observable, so two reads
// (another block size, another option) can be compared field by field.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "pdrnav/io/imu_log_reader.hpp"

namespace pdrnav_fuzz {

struct ImuReplay {
  std::vector<double> values;  // t, gyro, accel, mag of every sample
  std::vector<std::size_t> lines;
  std::string error;           // what() of the documented exception that ended it, or ""
  bool opened = false;
  bool has_mag = false;
  std::size_t rows_read = 0, rows_skipped = 0;
  std::string first_skip_reason;
  std::uint64_t bytes_consumed = 0;
};

inline void append_sample(ImuReplay& r, const pdrnav::ImuSample& s) {
  r.values.push_back(s.t);
  for (int i = 0; i < 3; ++i) r.values.push_back(s.gyro[i]);
  for (int i = 0; i < 3; ++i) r.values.push_back(s.accel[i]);
  for (int i = 0; i < 3; ++i) r.values.push_back(s.mag[i]);
  r.values.push_back(s.has_mag ? 1.0 : 0.0);
}

inline ImuReplay replay_imu_log(const std::string& path, const pdrnav::SensorProfile& profile,
                                const pdrnav::ImuLogReaderOptions& options) {
  ImuReplay r;
  r.error = expect_documented([&] {
    pdrnav::ImuLogReader reader(path, profile, options);
    r.opened = true;
    r.has_mag = reader.has_mag();
    pdrnav::ImuSample s;
    // A log is not kept in memory; the cap only bounds a harness run on a huge input.
    while (reader.next(s) && r.lines.size() < 100000) {
      append_sample(r, s);
      require(r.lines.empty() || reader.line() > r.lines.back(), "row line numbers do not increase");
      r.lines.push_back(reader.line());
      require(reader.bytes_consumed() <= reader.bytes_total() || reader.bytes_total() == 0,
              "bytes_consumed beyond bytes_total");
    }
    r.rows_read = reader.stats().rows_read;
    r.rows_skipped = reader.stats().rows_skipped;
    r.first_skip_reason = reader.stats().first_skip_reason;
    r.bytes_consumed = reader.bytes_consumed();
  });
  return r;
}

// Bitwise, so -0.0 and NaN payloads count too: a different block size must not change a bit.
inline bool same_values(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

inline bool is_gzip_error(const std::string& error) {
  return error.find("gzip data is truncated or corrupt") != std::string::npos ||
         error.find("after the gzip stream") != std::string::npos;
}

// a's rows are the first rows of b.
inline bool is_prefix(const ImuReplay& a, const ImuReplay& b) {
  return a.lines.size() <= b.lines.size() && std::equal(a.lines.begin(), a.lines.end(), b.lines.begin()) &&
         (a.values.empty() || std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(double)) == 0);
}

// "" if the two reads agree. A corrupt gzip stream is the one exception to "identical": its
// CRC is checked at the end of the stream, which a 1 MiB block reaches before the first row
// of a small file and a tiny block only after the rows before it (as it would for a large
// file), so then both must fail and one's rows must be the start of the other's.
inline std::string describe_difference(const ImuReplay& a, const ImuReplay& b) {
  if (is_gzip_error(a.error) || is_gzip_error(b.error)) {
    if (a.error.empty() || b.error.empty())
      return "corrupt gzip detected by one read only: '" + a.error + "' vs '" + b.error + "'";
    if (!is_prefix(a, b) && !is_prefix(b, a)) return "corrupt gzip: the rows read before the error differ";
    return {};
  }
  if (a.error != b.error) return "error differs: '" + a.error + "' vs '" + b.error + "'";
  if (a.opened != b.opened || a.has_mag != b.has_mag) return "open/has_mag differs";
  if (a.lines != b.lines) return "row lines differ (" + std::to_string(a.lines.size()) + " vs " +
                                 std::to_string(b.lines.size()) + " rows)";
  if (!same_values(a.values, b.values)) return "sample values differ";
  if (a.rows_read != b.rows_read || a.rows_skipped != b.rows_skipped) return "stats differ";
  if (a.first_skip_reason != b.first_skip_reason)
    return "first_skip_reason differs: '" + a.first_skip_reason + "' vs '" + b.first_skip_reason + "'";
  return {};
}

// The reader rejects nan and inf cells; with the canonical profile (unit scales, identity
// axes) every value it returns is a cell as written, so all must be finite. (A foreign
// profile's scale can overflow a huge finite cell, which the core then has to reject.)
inline void check_canonical_samples(const ImuReplay& r) {
  for (std::size_t i = 0; i + 11 <= r.values.size(); i += 11)
    for (std::size_t k = 0; k < 10; ++k)
      require(std::isfinite(r.values[i + k]), "canonical reader returned a non-finite value");
}

}  // namespace pdrnav_fuzz
