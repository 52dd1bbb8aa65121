#include "pdrnav/pipeline/run_job.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "pdrnav/aiding/heading_aid_loader.hpp"
#include "pdrnav/common/error.hpp"
#include "pdrnav/common/json_provenance.hpp"
#include "pdrnav/geo/site_field.hpp"
#include "pdrnav/io/aid_log_writer.hpp"
#include "pdrnav/io/output_guard.hpp"
#include "pdrnav/io/track_csv_writer.hpp"
#include "pdrnav/pipeline/walker_navigator.hpp"

namespace pdrnav {

namespace {
using Counts = std::map<std::string, std::uint64_t>;

void counts_field(JsonWriter& w, const char* key, const Counts& counts) {
  w.key(key).begin_object();
  for (const auto& [name, n] : counts) w.field(name, n);
  w.end_object();
}
}  // namespace

std::vector<std::string> run_warnings(const RunRequest& req, const RunSummary& s) {
  std::vector<std::string> w;
  auto u = [](std::uint64_t n) { return std::to_string(n); };
  const auto& t = s.pdr.timing;
  char buf[256];
  if (s.rows_skipped) w.push_back(u(s.rows_skipped) + " bad rows skipped; first: " + s.first_skip_reason);
  if (t.duplicate_rows || t.repeated_timestamps || t.gaps || t.time_reversals) {
    std::snprintf(buf, sizeof buf,
                  "timing: %llu duplicate rows dropped, %llu repeated timestamps, %llu gaps (longest %.1f ms), %llu time "
                  "reversals",
                  static_cast<unsigned long long>(t.duplicate_rows), static_cast<unsigned long long>(t.repeated_timestamps),
                  static_cast<unsigned long long>(t.gaps), 1e3 * t.longest_gap_s,
                  static_cast<unsigned long long>(t.time_reversals));
    w.push_back(buf);
  }
  if (s.pdr.gaps_bridged) {
    std::snprintf(buf, sizeof buf,
                  "%llu gaps bridged with the walker's last stride (%.2f s in all; %llu footfalls in bridged strides: "
                  "their steps are partly a guess)",
                  static_cast<unsigned long long>(s.pdr.gaps_bridged), s.pdr.bridged_s,
                  static_cast<unsigned long long>(s.pdr.bridged_footfalls));
    w.push_back(buf);
  }
  if (t.clock_jumps) {
    std::snprintf(buf, sizeof buf,
                  "the log's clock jumped back %.3f s at log time %.3f s (t = %.3f s): a new segment, the track "
                  "goes on; times after it are shifted by +%.3f s%s",
                  t.first_jump.jump_s, t.first_jump.log_t, t.first_jump.at_t, t.time_shift_s,
                  t.clock_jumps > 1 ? (" (" + u(t.clock_jumps) + " jumps in all)").c_str() : "");
    w.push_back(buf);
  }
  if (t.stray_rows) w.push_back(u(t.stray_rows) + " stray rows off the log's clock (integrated at the nominal step)");
  if (s.pdr.saturated_samples) w.push_back(u(s.pdr.saturated_samples) + " samples with the gyro at its range limit");
  if (s.pdr.accel_saturated_samples)
    w.push_back(u(s.pdr.accel_saturated_samples) + " samples with the accelerometer at its range limit");
  if (s.index_skips || s.index_wraps)
    w.push_back("sample index (time_unit: samples): " + u(s.index_skips) + " skips (" + u(s.index_missing) +
                " samples missing), " + u(s.index_wraps) + " wraps or restarts (the time went on from the row before)");
  if (s.found_no_stance()) {
    std::snprintf(buf, sizeof buf,
                  "no stance found: the sensor was never still for %.2f s (the zero-velocity detector's test), so "
                  "nothing could be aligned or tracked",
                  req.config.pdr.alignment.min_stance_s);
    w.push_back(buf);
  } else if (s.pdr.aligned_in_motion) {
    std::snprintf(buf, sizeof buf,
                  "the log starts in motion: aligned on the first stance (t = %.2f s); the gyro bias is unknown until "
                  "the walker stands still",
                  s.pdr.aligned_at_t);
    w.push_back(buf);
  }
  if (s.late_absolute) {
    char line[512];
    std::snprintf(line, sizeof line,
                  "the heading became absolute only at t = %.1f s, after %.0f m walked in the frame of the start "
                  "(pdr.alignment.initial_heading_deg): the track's headings before it read %.1f deg too %s; give "
                  "the initial heading, or start outdoors with the magnetometer's calibration circle",
                  s.late_absolute->t, s.late_absolute->distance_m, std::abs(s.late_absolute->turn_deg),
                  s.late_absolute->turn_deg > 0 ? "low" : "high");
    w.push_back(line);
  }
  if (s.pdr.gate_yields)
    w.push_back(u(s.pdr.gate_yields) +
                " stances taken although the INS velocity disagreed: no footfall for pdr.detector.velocity_gate_max_s, "
                "so the INS had lost its velocity (e.g. a swing beyond the gyro's range, or an aliased log)");
  if (s.pdr.slow_motions)
    w.push_back(u(s.pdr.slow_motions) + " stances ended by a slow motion of the foot (not still: raised or slid)");
  if (s.samples_not_passed) w.push_back(u(s.samples_not_passed) + " samples of over-long strides not passed to the aids");
  if (!s.classifier.disabled.empty())
    w.push_back(std::string("context classifier '") + kClassifierInstanceName + "': disabled: " + s.classifier.disabled +
                "; the context changed only on command from then on");
  for (const AidSummary& a : s.aid_summaries) {
    if (!a.disabled.empty())
      w.push_back("heading aid '" + a.instance + "': disabled: " + a.disabled + "; the run went on without it");
    if (a.refused)
      w.push_back("heading aid '" + a.instance + "': " + u(a.refused) + " outputs refused as implausible (taken as none); first: " +
                  a.first_refusal);
  }
  return w;
}

std::string run_summary_json(const RunRequest& req, const RunSummary& s) {
  const auto& t = s.pdr.timing;
  JsonWriter w;
  w.begin_object();
  write_json_provenance(w);
  w.field("command", "run").field("config", req.config.source);
  geo::write_site_json(w, req.config.site ? &*req.config.site : nullptr);
  w.key("origin");
  if (req.config.origin) {
    const geo::GeodeticPoint& o = *req.config.origin;
    w.begin_object().field("lat_deg", o.lat_deg).field("lon_deg", o.lon_deg).field("alt_m", o.alt_m).end_object();
  } else {
    w.null();
  }
  w.field("input", req.input)
      .field("sensor", req.profile.name)
      .field("samples", s.samples)
      .field("rows_skipped", s.rows_skipped)
      .field("footfalls", s.footfalls)
      .field("distance_m", s.distance_m)
      .field("duration_s", s.duration_s)
      .field("wall_s", s.wall_s)
      .field("samples_per_s", s.samples_per_s);
  w.key("final_position_m").begin_array().value(s.final_position.x()).value(s.final_position.y()).value(s.final_position.z()).end_array();
  w.field("final_heading_deg", s.final_heading_deg)
      .field("mount_yaw_deg", s.mount_yaw_deg)
      .field("mount_yaw_strides", s.mount_yaw_strides)
      .field("mount_yaw_fixed", s.mount_yaw_fixed)
      .field("aligned_at_s", s.pdr.aligned_at_t)
      .field("still_samples", s.pdr.still_samples)
      .field("saturated_samples", s.pdr.saturated_samples)
      .field("accel_saturated_samples", s.pdr.accel_saturated_samples)
      .field("rolling_height_m", s.pdr.rolling_height_m)
      .field("rolling_height_sigma_m", s.pdr.rolling_height_sigma_m);
  const auto vec = [&w](const char* key, const Eigen::Vector3d& v, double scale) {
    w.key(key).begin_array().value(v.x() * scale).value(v.y() * scale).value(v.z() * scale).end_array();
  };
  const double deg = 180.0 / std::numbers::pi;
  vec("gyro_bias_deg_s", s.pdr.gyro_bias_rad_s, deg);
  vec("gyro_bias_sigma_deg_s", s.pdr.gyro_bias_sigma_rad_s, deg);
  vec("first_footfall_gyro_bias_deg_s", s.pdr.first_footfall_gyro_bias_rad_s, deg);
  vec("accel_bias_mps2", s.pdr.accel_bias_mps2, 1.0);
  vec("accel_bias_sigma_mps2", s.pdr.accel_bias_sigma_mps2, 1.0);
  w.key("timing")
      .begin_object()
      .field("duplicate_rows", t.duplicate_rows)
      .field("repeated_timestamps", t.repeated_timestamps)
      .field("gaps", t.gaps)
      .field("longest_gap_s", t.longest_gap_s)
      .field("time_reversals", t.time_reversals)
      .field("clock_jumps", t.clock_jumps)
      .field("stray_rows", t.stray_rows)
      .field("time_shift_s", t.time_shift_s)
      .field("gaps_bridged", s.pdr.gaps_bridged)
      .field("bridged_s", s.pdr.bridged_s)
      .field("bridged_footfalls", s.pdr.bridged_footfalls)
      .field("index_skips", s.index_skips)
      .field("index_missing", s.index_missing)
      .field("index_wraps", s.index_wraps)
      .end_object();
  w.key("aids").begin_array();
  for (const auto& a : s.aids) w.value(a);
  w.end_array();
  w.field("context_switches", s.context_switches).field("aided_footfalls", s.aided_footfalls);
  w.key("aid_summaries").begin_array();
  for (const auto& a : s.aid_summaries)
    w.begin_object()
        .field("instance", a.instance)
        .field("footfalls", a.footfalls)
        .field("spoke", a.spoke)
        .field("disturbed", a.disturbed)
        .field("last_status", a.last_status)
        .field("refused", a.refused)
        .field("first_refusal", a.first_refusal)
        .field("disabled", a.disabled)
        .end_object();
  w.end_array();
  counts_field(w, "context_footfalls", s.context_footfalls);
  w.key("classifier").begin_object().field("type", s.classifier.type).field("disabled", s.classifier.disabled);
  counts_field(w, "proposals", s.classifier.proposals);
  w.end_object();
  w.key("plugin_files").begin_object();
  for (const auto& [key, path] : s.plugin_files) w.field(key, path);
  w.end_object();
  w.key("warnings").begin_array();
  for (const auto& line : s.warnings) w.value(line);
  w.end_array();
  w.field("track", req.output).end_object();
  return w.str();
}

RunSummary run_pipeline(const RunRequest& request) {
  const auto t0 = std::chrono::steady_clock::now();
  // Before anything is opened for writing: an output must never replace an input.
  OutputGuard()
      .input("--input", request.input)
      .input("--config", request.config.source)
      .output("--output", request.output)
      .output("--aid-log", request.aid_log)
      .check();
  ImuLogReaderOptions options;
  options.skip_bad_rows = request.config.skip_bad_rows;
  ImuLogReader reader(request.input, request.profile, options);
  WalkerNavigator walker({request.config, request.profile, request.context_timeline, request.warn, request.verbose, ""});
  std::unique_ptr<TrackCsvWriter> writer;
  if (!request.output.empty()) {
    std::optional<geo::LocalGeodeticFrame> frame;
    if (request.config.origin) frame.emplace(*request.config.origin);
    writer = std::make_unique<TrackCsvWriter>(request.output, request.durable, std::move(frame));
  }
  std::unique_ptr<AidLogWriter> aid_log;
  // Asked for, it is written even without aids (then the header alone says there were none).
  if (!request.aid_log.empty()) {
    aid_log = std::make_unique<AidLogWriter>(request.aid_log, request.durable);
    walker.observe_footfalls([&aid_log](const Footfall& f, const HeadingFusion& fusion) {
      const auto& active = fusion.contexts().active_instances();
      for (std::size_t i = 0; i < fusion.aids().size(); ++i) {
        const std::string& name = fusion.aids()[i]->instance_name();
        aid_log->write(f.t, f.index, name, std::find(active.begin(), active.end(), name) != active.end(),
                       fusion.last_outputs()[i]);
      }
      if (fusion.classifier())
        aid_log->write_proposal(f.t, f.index, kClassifierInstanceName, fusion.contexts().automatic(),
                                fusion.last_proposal());
    });
  }

  ImuSample s;
  std::uint64_t n = 0;
  const double total = static_cast<double>(std::max<std::uint64_t>(reader.bytes_total(), 1));
  while (reader.next(s)) {
    ++n;
    const TrackPoint* p = nullptr;
    try {
      p = walker.push(s);
    } catch (const SampleTimeError& e) {
      throw InputError(reader.path(), reader.line(), e.what());
    }
    if (p) {
      if (writer) writer->write(*p);
      if (request.on_point) request.on_point(*p);
    }
    // A stream (stdin, a pipe, a FIFO) has no size: no fraction to show.
    if (request.progress && reader.bytes_total() > 0 && (n & 0xFFFF) == 0)
      request.progress(static_cast<double>(reader.bytes_consumed()) / total);
  }
  if (const TrackPoint* p = walker.finish()) {
    if (writer) writer->write(*p);
    if (request.on_point) request.on_point(*p);
  }
  if (writer) writer->close();
  if (aid_log) aid_log->close();
  if (request.progress && reader.bytes_total() > 0) request.progress(1.0);

  RunSummary summary = walker.summary();
  summary.rows_skipped = reader.stats().rows_skipped;
  summary.index_skips = reader.stats().index_skips;
  summary.index_missing = reader.stats().index_missing;
  summary.index_wraps = reader.stats().index_wraps;
  summary.first_skip_reason = reader.stats().first_skip_reason;
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary.samples_per_s = summary.wall_s > 0 ? static_cast<double>(n) / summary.wall_s : 0.0;
  summary.warnings = run_warnings(request, summary);
  return summary;
}

}  // namespace pdrnav
