#pragma once
// The replay pipeline, one way: IMU log -> PDR core -> footfalls -> track -> track CSV.
// `pdrnav run` is a thin wrapper over this, and the integration tests call it directly.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "pdrnav/config/run_config.hpp"
#include "pdrnav/io/imu_log_reader.hpp"
#include "pdrnav/pipeline/run_summary.hpp"
#include "pdrnav/pipeline/walker_navigator.hpp"  // effective_pdr_parameters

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
  // Called with each track point as it is made (after the track writer has it): the Python
  // module collects the track in memory this way, from the same loop as the CLI's.
  std::function<void(const TrackPoint&)> on_point;
};

// The warnings of a finished run (RunSummary::warnings), from its figures.
std::vector<std::string> run_warnings(const RunRequest& request, const RunSummary& summary);

// The summary as one JSON object (`pdrnav run --json`; the Python module's Result.summary).
std::string run_summary_json(const RunRequest& request, const RunSummary& summary);

// Runs the whole pipeline. Errors in the input throw InputError after the track rows written
// so far have been flushed and the file closed.
RunSummary run_pipeline(const RunRequest& request);

}  // namespace pdrnav
