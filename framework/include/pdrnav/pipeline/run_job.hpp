#pragma once
// The replay pipeline, one way: IMU log -> PDR core -> footfalls -> track -> track CSV.
// `pdrnav run` is a thin wrapper over this, and the integration tests call it directly.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "pdrnav/config/run_config.hpp"
#include "pdrnav/core/pdr_core.hpp"
#include "pdrnav/io/imu_log_reader.hpp"

namespace pdrnav {

struct RunRequest {
  std::string input;        // IMU log (.csv or .csv.gz; "-" for stdin)
  std::string output;       // track CSV ("-" for stdout, "" for none)
  std::string aid_log;      // aid log CSV (io/aid_log_writer.hpp), "" for none
  SensorProfile profile = SensorProfile::canonical();
  RunConfig config;
  // Called now and then with the fraction of the input read (0..1); never for a stream
  // (stdin, a pipe, a FIFO), whose size is unknown.
  std::function<void(double)> progress;
  // Context commands for a replay, "0:outdoor,600:indoor,..." (s from the first sample).
  std::string context_timeline;
  // Where plugin log lines and load warnings go, one whole line each ("pdrnav: warning: ...";
  // empty: stderr). The CLI routes them past its progress bar.
  std::function<void(const std::string&)> warn;
  // Pass the plugins' info lines too (e.g. each background calibration), not only warnings.
  bool verbose = false;
  // fsync the track and the aid log after every row (each row is flushed anyway): a power
  // cut, not only a killed process, then loses at most the footfall in progress.
  bool durable = false;
};

// What one heading-aiding instance said over the run.
struct AidSummary {
  std::string instance;
  std::uint64_t footfalls = 0;   // footfalls it saw (active or not)
  std::uint64_t spoke = 0;       // with a heading or a correction
  std::uint64_t disturbed = 0;   // with PDRNAV_FLAG_DISTURBED
  std::string last_status;
  std::uint64_t refused = 0;     // outputs refused as implausible (plugin_output_validation.hpp)
  std::string first_refusal;     // why, the first time
  std::string disabled;          // why the instance was taken out of the run, "" if it never was
};

// What the context classifier proposed over the run.
struct ClassifierSummary {
  std::string type;                               // "" without a classifier
  std::map<std::string, std::uint64_t> proposals; // footfalls per proposed context ("none": no opinion)
  std::string disabled;                           // why it was taken out of the run, "" if never
};

struct RunSummary {
  std::uint64_t samples = 0;        // rows read from the log
  std::uint64_t rows_skipped = 0;   // bad rows skipped (skip_bad_rows)
  // A sample-index time column's skips, indices missing, wraps (ImuLogReaderStats).
  std::uint64_t index_skips = 0, index_missing = 0, index_wraps = 0;
  std::string first_skip_reason;
  std::uint64_t footfalls = 0;
  double distance_m = 0.0;          // horizontal path length of the track
  double duration_s = 0.0;          // time span of the log
  double wall_s = 0.0;              // processing time
  double samples_per_s = 0.0;
  Eigen::Vector3d final_position = Eigen::Vector3d::Zero();
  double final_heading_deg = 0.0;
  PdrStats pdr;
  std::uint64_t context_switches = 0;
  std::uint64_t aided_footfalls = 0;     // footfalls whose heading an aid set
  std::uint64_t samples_not_passed = 0;  // samples beyond the per-stride buffer for aids
  std::vector<std::string> aids;         // loaded instance names
  std::vector<AidSummary> aid_summaries; // in the order of aids
  ClassifierSummary classifier;
  std::map<std::string, std::uint64_t> context_footfalls;  // footfalls the host spent in each context
  // Files the aids' parameters name ("INSTANCE.KEY", path; plugin_file_parameters()): the
  // magnetometer module's calibration file is written next to the config.
  std::vector<std::pair<std::string, std::string>> plugin_files;
  // The mount yaw the track's walking headings use (MountYawEstimator) and the strides it
  // rests on (0: from the sensor profile's mount_yaw_deg, or no usable stride).
  double mount_yaw_deg = 0.0;
  std::uint64_t mount_yaw_strides = 0;
  bool mount_yaw_fixed = false;
  // One line each for what a user should know about this run (skipped rows, timing faults,
  // a clipping gyro, an alignment in motion, no stance at all, ...): the text summary and
  // --json both carry them.
  std::vector<std::string> warnings;
  // Samples came in but none was ever still: nothing aligned, nothing tracked.
  bool found_no_stance() const { return samples > 0 && pdr.samples_navigated == 0; }
};

// The warnings of a finished run (RunSummary::warnings), from its figures.
std::vector<std::string> run_warnings(const RunRequest& request, const RunSummary& summary);

// Runs the whole pipeline. Errors in the input throw InputError after the track rows written
// so far have been flushed and the file closed.
RunSummary run_pipeline(const RunRequest& request);

// The PDR parameters implied by a config and a sensor profile (e.g. the gyro range).
PdrParameters effective_pdr_parameters(const RunConfig& config, const SensorProfile& profile);

}  // namespace pdrnav
