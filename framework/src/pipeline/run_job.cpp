#include "pdrnav/pipeline/run_job.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "pdrnav/aiding/heading_aid_loader.hpp"
#include "pdrnav/aiding/heading_fusion.hpp"
#include "pdrnav/common/error.hpp"
#include "pdrnav/io/aid_log_writer.hpp"
#include "pdrnav/io/output_guard.hpp"
#include "pdrnav/io/track_csv_writer.hpp"
#include "pdrnav/sdk/plugin_abi.h"
#include "pdrnav/track/track_builder.hpp"

namespace pdrnav {

namespace {
// Samples handed to the aids per stride; a stride longer than this (a minute at 1 kHz)
// passes only its first samples, which are counted.
constexpr std::size_t kMaxStrideSamples = 65536;

// IGRF-14 at the configured site, for the aids (declination, reference field).
std::optional<geo::SiteField> reference_field(const RunConfig& c) {
  if (!c.site) return std::nullopt;
  try {
    return geo::site_field(*c.site, geo::IgrfModel::load(geo::locate_igrf_coefficients()));
  } catch (const std::out_of_range& e) {
    throw ConfigError((c.source.empty() ? std::string("site") : c.source + ": site") + ": " + e.what());
  }
}

std::unique_ptr<HeadingFusion> make_heading_fusion(const RunRequest& request, RunSummary& summary) {
  const RunConfig& c = request.config;
  if (!c.aiding && !c.classifier && c.contexts.active.empty() && request.context_timeline.empty()) return nullptr;
  // Kept by the plugin hosts for the whole run: captures only what outlives this function.
  auto warn = [&request](const std::string& line, const char* level = "warning") {
    const std::string text = std::string("pdrnav: ") + level + ": " + line;
    if (request.warn) {
      request.warn(text);
    } else {
      std::fprintf(stderr, "%s\n", text.c_str());
    }
  };
  std::vector<std::unique_ptr<HeadingAid>> aids;
  if (c.aiding) {
    std::vector<std::string> warnings;
    const PluginLogLevel least = request.verbose ? PluginLogLevel::info : PluginLogLevel::warning;
    PluginLogSink sink = [warn, least](PluginLogLevel level, const std::string& instance, const std::string& message) {
      if (level >= least) warn(instance + ": " + message, to_string(level));
    };
    aids = load_heading_aids(*c.aiding, c.source, sink, warnings, reference_field(c));
    c.aiding->reject_unknown_keys();
    for (const auto& w : warnings) warn(w);
  }
  for (const auto& a : aids) {
    summary.aids.push_back(a->instance_name());
    summary.aid_summaries.push_back({a->instance_name(), 0, 0, 0, "", 0, "", ""});
  }
  std::unique_ptr<ContextClassifier> classifier;
  if (c.classifier) {
    std::vector<std::string> warnings;
    PluginLogSink sink = [warn](PluginLogLevel level, const std::string& instance, const std::string& message) {
      if (level >= PluginLogLevel::warning) warn(instance + ": " + message, to_string(level));
    };
    classifier = load_context_classifier(*c.classifier, c.aiding, c.source, sink, warnings, reference_field(c));
    for (const auto& w : warnings) warn(w);
    if (classifier) summary.classifier.type = classifier->type();
  }
  ContextManager contexts(c.contexts);
  return std::make_unique<HeadingFusion>(std::move(aids), std::move(contexts), std::move(classifier));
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

PdrParameters effective_pdr_parameters(const RunConfig& config, const SensorProfile& profile) {
  PdrParameters p = config.pdr;
  // Treat the last half percent of the range as clipped: saturation is rarely exact.
  if (profile.gyro_range_rad_s > 0) p.filter.gyro_saturation_rad_s = 0.995 * profile.gyro_range_rad_s;
  if (profile.accel_range_mps2 > 0) p.filter.accel_saturation_mps2 = 0.995 * profile.accel_range_mps2;
  if (profile.gyro_bias_rad_s > 0) p.filter.initial_gyro_bias_sigma_rad_s = profile.gyro_bias_rad_s;
  return p;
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
  RunSummary summary;
  ImuLogReaderOptions options;
  options.skip_bad_rows = request.config.skip_bad_rows;
  ImuLogReader reader(request.input, request.profile, options);
  PdrCore core(effective_pdr_parameters(request.config, request.profile));
  std::unique_ptr<HeadingFusion> fusion = make_heading_fusion(request, summary);
  std::vector<ContextCommand> timeline;
  if (!request.context_timeline.empty()) timeline = parse_context_timeline(request.context_timeline);
  TrackBuilder track(request.profile.mount_yaw_rad);
  std::unique_ptr<TrackCsvWriter> writer;
  if (!request.output.empty()) {
    std::optional<geo::LocalGeodeticFrame> frame;
    if (request.config.origin) frame.emplace(*request.config.origin);
    writer = std::make_unique<TrackCsvWriter>(request.output, request.durable, std::move(frame));
  }
  std::unique_ptr<AidLogWriter> aid_log;
  // Asked for, it is written even without aids (then the header alone says there were none).
  if (!request.aid_log.empty()) aid_log = std::make_unique<AidLogWriter>(request.aid_log, request.durable);

  if (fusion) core.record_stride_samples(true, kMaxStrideSamples);
  auto emit = [&](const Footfall& f) {
    const TrackPoint* p = nullptr;
    if (fusion) {
      const FusedHeading& h = fusion->on_footfall(f, core.footfall_samples());
      summary.context_switches += h.switched;
      summary.aided_footfalls += h.source != "pdr";
      p = &track.add(f, h.correction_rad, h.variance_rad2, h.source, h.context, h.absolute);
      const auto& active = fusion->contexts().active_instances();
      for (std::size_t i = 0; i < fusion->aids().size(); ++i) {
        const HeadingOutput& o = fusion->last_outputs()[i];
        AidSummary& a = summary.aid_summaries[i];
        ++a.footfalls;
        a.spoke += o.kind != HeadingOutput::Kind::none;
        a.disturbed += (o.flags & PDRNAV_FLAG_DISTURBED) != 0;
        if (!o.status.empty()) a.last_status = o.status;
        if (!o.refused.empty() && a.refused++ == 0) a.first_refusal = o.refused;
        if (a.disabled.empty()) a.disabled = fusion->disabled_reason(i);
        if (aid_log)
          aid_log->write(f.t, f.index, a.instance, std::find(active.begin(), active.end(), a.instance) != active.end(), o);
      }
      if (fusion->classifier()) {
        const ContextProposal& proposal = fusion->last_proposal();
        ClassifierSummary& cs = summary.classifier;
        ++cs.proposals[proposal.context.empty() ? "none" : proposal.context];
        if (cs.disabled.empty()) cs.disabled = fusion->classifier_disabled_reason();
        if (aid_log) aid_log->write_proposal(f.t, f.index, kClassifierInstanceName, fusion->contexts().automatic(), proposal);
      }
      ++summary.context_footfalls[h.context];
    } else {
      p = &track.add(f);
    }
    if (writer) writer->write(*p);
  };

  ImuSample s;
  double first_t = 0.0, last_t = 0.0;
  std::uint64_t n = 0;
  const double total = static_cast<double>(std::max<std::uint64_t>(reader.bytes_total(), 1));
  while (reader.next(s)) {
    if (n == 0) {
      first_t = s.t;
      if (fusion && !timeline.empty()) fusion->contexts().set_timeline(timeline, first_t);
    }
    last_t = s.t;
    ++n;
    bool closed = false;
    try {
      closed = core.push(s);
    } catch (const SampleTimeError& e) {
      throw InputError(reader.path(), reader.line(), e.what());
    }
    if (closed) emit(core.footfall());
    // A stream (stdin, a pipe, a FIFO) has no size: no fraction to show.
    if (request.progress && reader.bytes_total() > 0 && (n & 0xFFFF) == 0)
      request.progress(static_cast<double>(reader.bytes_consumed()) / total);
  }
  if (core.finish()) emit(core.footfall());
  if (writer) writer->close();
  if (aid_log) aid_log->close();
  if (request.progress && reader.bytes_total() > 0) request.progress(1.0);

  summary.samples = n;
  summary.rows_skipped = reader.stats().rows_skipped;
  summary.index_skips = reader.stats().index_skips;
  summary.index_missing = reader.stats().index_missing;
  summary.index_wraps = reader.stats().index_wraps;
  summary.first_skip_reason = reader.stats().first_skip_reason;
  summary.pdr = core.stats();
  summary.samples_not_passed = core.samples_not_recorded();
  summary.footfalls = summary.pdr.footfalls;
  summary.distance_m = track.distance_m();
  summary.duration_s = last_t - first_t + summary.pdr.timing.time_shift_s;  // across clock jumps
  summary.final_position = track.last().position;
  summary.final_heading_deg = track.last().heading_rad * 180.0 / std::numbers::pi;
  summary.mount_yaw_deg = track.mount_yaw().yaw_rad() * 180.0 / std::numbers::pi;
  summary.mount_yaw_strides = track.mount_yaw().strides_used();
  summary.mount_yaw_fixed = track.mount_yaw().fixed();
  if (request.config.aiding) summary.plugin_files = plugin_file_parameters(*request.config.aiding);
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary.samples_per_s = summary.wall_s > 0 ? static_cast<double>(n) / summary.wall_s : 0.0;
  summary.warnings = run_warnings(request, summary);
  return summary;
}

}  // namespace pdrnav
