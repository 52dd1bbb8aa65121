#include "pdrnav/pipeline/run_job.hpp"

#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>

#include "pdrnav/io/track_csv_writer.hpp"
#include "pdrnav/track/track_builder.hpp"

namespace pdrnav {

PdrParameters effective_pdr_parameters(const RunConfig& config, const SensorProfile& profile) {
  PdrParameters p = config.pdr;
  // Treat the last half percent of the range as clipped: saturation is rarely exact.
  if (profile.gyro_range_rad_s > 0) p.filter.gyro_saturation_rad_s = 0.995 * profile.gyro_range_rad_s;
  return p;
}

RunSummary run_pipeline(const RunRequest& request) {
  const auto t0 = std::chrono::steady_clock::now();
  ImuLogReaderOptions options;
  options.skip_bad_rows = request.config.skip_bad_rows;
  ImuLogReader reader(request.input, request.profile, options);
  PdrCore core(effective_pdr_parameters(request.config, request.profile));
  TrackBuilder track;
  std::unique_ptr<TrackCsvWriter> writer;
  if (!request.output.empty()) writer = std::make_unique<TrackCsvWriter>(request.output);

  RunSummary summary;
  auto emit = [&](const Footfall& f) {
    const TrackPoint& p = track.add(f);
    if (writer) writer->write(p);
  };

  ImuSample s;
  double first_t = 0.0, last_t = 0.0;
  std::uint64_t n = 0;
  const double total = static_cast<double>(std::max<std::uint64_t>(reader.bytes_total(), 1));
  while (reader.next(s)) {
    if (n == 0) first_t = s.t;
    last_t = s.t;
    ++n;
    if (core.push(s)) emit(core.footfall());
    if (request.progress && (n & 0xFFFF) == 0) request.progress(static_cast<double>(reader.bytes_consumed()) / total);
  }
  if (core.finish()) emit(core.footfall());
  if (writer) writer->close();
  if (request.progress) request.progress(1.0);

  summary.samples = n;
  summary.rows_skipped = reader.stats().rows_skipped;
  summary.first_skip_reason = reader.stats().first_skip_reason;
  summary.pdr = core.stats();
  summary.footfalls = summary.pdr.footfalls;
  summary.distance_m = track.distance_m();
  summary.duration_s = last_t - first_t;
  summary.final_position = track.last().position;
  summary.final_heading_deg = track.last().heading_rad * 180.0 / std::numbers::pi;
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary.samples_per_s = summary.wall_s > 0 ? static_cast<double>(n) / summary.wall_s : 0.0;
  return summary;
}

}  // namespace pdrnav
