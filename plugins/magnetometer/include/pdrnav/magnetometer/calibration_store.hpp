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

// kImplausible: the file is intact (checksum good) but a value is physically impossible
// for a magnetometer calibration; the caller treats it like a missing file.
enum class LoadStatus { kOk, kMissing, kCorrupt, kUnsupportedVersion, kImplausible };

// Plausibility limits on a loaded calibration. Generous: they refuse what no magnetometer
// and no fit can produce, not a poor calibration (the gates judge that).
struct PlausibilityLimits {
  double max_hard_iron_uT = 1000.0;      // |hard iron|, |vertical offset|: beyond any MEMS range (+-8 G)
  double min_field_radius_uT = 1.0;      // horizontal Earth field is 0-42 uT; a sensor scale error
  double max_field_radius_uT = 100.0;    // or a weak-field site moves it, but not outside this
  double min_soft_iron_scale = 0.1;      // singular values of the 2x2 correction (about 1 in uT)
  double max_soft_iron_scale = 10.0;
  double max_soft_iron_condition = 10.0; // the ellipse's axis ratio (calibration.max_axis_ratio <= 10)
  double max_misalignment_error = 1e-6;  // |M^T M - I| of the Step 1 rotation (12 digits printed)
  std::size_t min_points = 5;            // an ellipse needs five
  std::size_t max_points = 1000000000;   // a day at 10 kHz
  int max_solver_iterations = 1000000;
};

// "" when `c` is within `limits`, else the first reason it is not (one line).
std::string implausibility(const MagnetometerCalibration& c, const PlausibilityLimits& limits = {});

// Largest file load_calibration() reads (a real one is under 2 KiB).
inline constexpr std::size_t kMaxCalibrationFileBytes = std::size_t(64) << 10;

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
// When `path` is a symbolic link the file it points to is replaced and the link kept.
void save_calibration(const std::string& path, const StoredCalibration& value, const SaveOptions& options = {});

// Refuses (kCorrupt) anything but a regular file, before reading it: a FIFO or a device
// would block or never end. Every message is one line with file content made printable.
LoadResult load_calibration(const std::string& path) noexcept;

}  // namespace pdrnav::magnetometer
