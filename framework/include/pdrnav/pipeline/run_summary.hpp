#pragma once
// What a walker's navigation did: the figures `pdrnav run` prints and --json carries, and a
// live walker's status.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "pdrnav/core/pdr_core.hpp"

namespace pdrnav {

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
  // Where an absolute heading first set the track's heading, when the walk had gone a long way
  // in the frame relative to the start before it (a walk that starts indoors): the track up
  // to then is turned from the world's by the frame's change there.
  struct LateAbsolute {
    double t = 0.0;
    double distance_m = 0.0;  // walked before, relative to the start
    double turn_deg = 0.0;    // how far the frame turned (clockwise)
  };
  std::optional<LateAbsolute> late_absolute;
  // One line each for what a user should know about this run (skipped rows, timing faults,
  // a clipping gyro, an alignment in motion, no stance at all, ...): the text summary and
  // --json both carry them.
  std::vector<std::string> warnings;
  // Samples came in but none was ever still: nothing aligned, nothing tracked.
  bool found_no_stance() const { return samples > 0 && pdr.samples_navigated == 0; }
};

}  // namespace pdrnav
