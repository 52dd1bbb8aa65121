#pragma once
// Persistence of a magnetometer calibration: one YAML file (docs/formats.md, "Magnetometer
// calibration file"), written atomically and checked on load. Loading never throws for a
// missing, corrupt or foreign-version file: the caller decides (warn and use defaults).
#include <cstddef>
#include <optional>
#include <string>

#include "pdrnav/magnetometer/magnetometer_calibration.hpp"

namespace pdrnav::magnetometer {

inline constexpr const char* kCalibrationFormat = "pdrnav-magnetometer-calibration";
inline constexpr int kCalibrationVersion = 1;

struct CalibrationSite {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double altitude_m = 0.0;
};

// When and where the calibration was made.
struct CalibrationOrigin {
  double data_t_start_s = 0.0;        // log time of the first and last point used
  double data_t_end_s = 0.0;
  std::string source;                 // e.g. the log's path (free text)
  std::optional<CalibrationSite> site;
  // true: the points were tilt-compensated (levelled with the accelerometer roll/pitch)
  // before the fit, so apply() takes levelled vectors, not body vectors.
  bool levelled_input = false;
};

struct StoredCalibration {
  MagnetometerCalibration calibration;
  CalibrationOrigin origin;
};

enum class LoadStatus { kOk, kMissing, kCorrupt, kUnsupportedVersion };

struct LoadResult {
  LoadStatus status = LoadStatus::kMissing;
  std::string message;                    // "" when ok; one line otherwise
  std::optional<StoredCalibration> value; // set only when ok
  bool ok() const { return status == LoadStatus::kOk; }
};

// Test hook: stop after this many bytes of the temporary file as if the process had died
// there (the temporary file stays, the target is untouched) and throw.
struct SaveOptions {
  std::optional<std::size_t> simulate_crash_after_bytes;
};

// The payload as the checksum sees it: every key but `checksum`, in the writer's own
// formatting (numbers to 12 significant digits), so a reformatted but equal file still checks.
std::string canonical_payload(const StoredCalibration& value);

// Writes `path` atomically: a temporary file in the same directory, fsync, rename, fsync of
// the directory. Throws std::runtime_error ("PATH: why") on failure; the old file stays.
void save_calibration(const std::string& path, const StoredCalibration& value, const SaveOptions& options = {});

LoadResult load_calibration(const std::string& path) noexcept;

}  // namespace pdrnav::magnetometer
