#include "pdrnav/pipeline/walker_navigator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "pdrnav/aiding/heading_aid_loader.hpp"
#include "pdrnav/common/error.hpp"
#include "pdrnav/sdk/angles.hpp"
#include "pdrnav/sdk/plugin_abi.h"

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

std::unique_ptr<HeadingFusion> make_heading_fusion(const WalkerOptions& options, RunSummary& summary) {
  const RunConfig& c = options.config;
  if (!c.aiding && !c.classifier && c.contexts.active.empty() && options.context_timeline.empty()) return nullptr;
  // Kept by the plugin hosts for the whole run: captures only what outlives this function.
  auto warn = [sink = options.warn](const std::string& line, const char* level = "warning") {
    const std::string text = std::string("pdrnav: ") + level + ": " + line;
    if (sink) {
      sink(text);
    } else {
      std::fprintf(stderr, "%s\n", text.c_str());
    }
  };
  std::vector<std::unique_ptr<HeadingAid>> aids;
  if (c.aiding) {
    std::vector<std::string> warnings;
    const PluginLogLevel least = options.verbose ? PluginLogLevel::info : PluginLogLevel::warning;
    PluginLogSink sink = [warn, least](PluginLogLevel level, const std::string& instance, const std::string& message) {
      if (level >= least) warn(instance + ": " + message, to_string(level));
    };
    aids = load_heading_aids(*c.aiding, c.source, sink, warnings, reference_field(c), options.plugin_file_tag);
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
    classifier = load_context_classifier(*c.classifier, c.aiding, c.source, sink, warnings, reference_field(c),
                                         options.plugin_file_tag);
    for (const auto& w : warnings) warn(w);
    if (classifier) summary.classifier.type = classifier->type();
  }
  ContextManager contexts(c.contexts);
  return std::make_unique<HeadingFusion>(std::move(aids), std::move(contexts), std::move(classifier));
}
}  // namespace

PdrParameters effective_pdr_parameters(const RunConfig& config, const SensorProfile& profile) {
  PdrParameters p = config.pdr;
  // Treat the last half percent of the range as clipped: saturation is rarely exact.
  if (profile.gyro_range_rad_s > 0) p.filter.gyro_saturation_rad_s = 0.995 * profile.gyro_range_rad_s;
  if (profile.accel_range_mps2 > 0) p.filter.accel_saturation_mps2 = 0.995 * profile.accel_range_mps2;
  if (profile.gyro_bias_rad_s > 0) p.filter.initial_gyro_bias_sigma_rad_s = profile.gyro_bias_rad_s;
  return p;
}

WalkerNavigator::WalkerNavigator(WalkerOptions options)
    : options_(std::move(options)), track_(options_.profile.mount_yaw_rad) {
  if (!options_.context_timeline.empty()) timeline_ = parse_context_timeline(options_.context_timeline);
  fusion_ = make_heading_fusion(options_, totals_);
  start();
}

WalkerNavigator::~WalkerNavigator() = default;

void WalkerNavigator::start() {
  core_ = std::make_unique<PdrCore>(effective_pdr_parameters(options_.config, options_.profile));
  if (fusion_) core_->record_stride_samples(true, kMaxStrideSamples);
}

const TrackPoint* WalkerNavigator::push(const ImuSample& s) {
  if (samples_ == 0) {
    first_t_ = s.t;
    if (fusion_ && !timeline_.empty()) fusion_->contexts().set_timeline(timeline_, first_t_);
  }
  last_t_ = s.t;
  ++samples_;
  return core_->push(s) ? on_footfall() : nullptr;
}

const TrackPoint* WalkerNavigator::finish() { return core_->finish() ? on_footfall() : nullptr; }

const TrackPoint* WalkerNavigator::on_footfall() {
  const Footfall& f = core_->footfall();
  ++points_;
  double correction = 0.0, variance = -1.0;
  const FusedHeading* h = nullptr;
  if (fusion_) {
    h = &fusion_->on_footfall(f, core_->footfall_samples());
    correction = h->correction_rad;
    variance = h->variance_rad2;
    totals_.context_switches += h->switched;
    totals_.aided_footfalls += h->source != "pdr";
    ++totals_.context_footfalls[h->context];
    for (std::size_t i = 0; i < fusion_->aids().size(); ++i) {
      const HeadingOutput& o = fusion_->last_outputs()[i];
      AidSummary& a = totals_.aid_summaries[i];
      ++a.footfalls;
      a.spoke += o.kind != HeadingOutput::Kind::none;
      a.disturbed += (o.flags & PDRNAV_FLAG_DISTURBED) != 0;
      if (!o.status.empty()) a.last_status = o.status;
      if (!o.refused.empty() && a.refused++ == 0) a.first_refusal = o.refused;
      if (a.disabled.empty()) a.disabled = fusion_->disabled_reason(i);
    }
    if (fusion_->classifier()) {
      const ContextProposal& proposal = fusion_->last_proposal();
      ClassifierSummary& cs = totals_.classifier;
      ++cs.proposals[proposal.context.empty() ? "none" : proposal.context];
      if (cs.disabled.empty()) cs.disabled = fusion_->classifier_disabled_reason();
    }
    if (observer_) observer_(f, *fusion_);
  }
  if (wanted_heading_rad_) {
    // The walking direction the step would have, with the mount yaw known so far.
    const double walking = f.heading_rad + correction + heading_offset_rad_ + track_.mount_yaw().yaw_rad();
    heading_offset_rad_ = angles::wrap_pi(heading_offset_rad_ + angles::wrap_pi(*wanted_heading_rad_ - walking));
    wanted_heading_rad_.reset();
  }
  const double total = heading_offset_rad_ == 0.0 ? correction : angles::wrap_pi(correction + heading_offset_rad_);
  if (h && h->absolute && !was_absolute_) {
    // A calibration circle at the start takes some 20-40 m; beyond kLateAbsoluteM the track
    // walked so far is in the wrong frame, and the user should know (run_job's warning).
    was_absolute_ = true;
    if (track_.distance_m() >= kLateAbsoluteM)
      totals_.late_absolute = RunSummary::LateAbsolute{f.t, track_.distance_m(),
                                                       angles::wrap_pi(total - last_total_) * 180.0 / std::numbers::pi};
  }
  last_total_ = total;
  if (h) return &track_.add(f, total, variance, h->source, h->context, h->absolute);
  return &track_.add(f, total);
}

void WalkerNavigator::request_context(const std::string& context) {
  if (!fusion_) throw ConfigError("this walker has no heading aiding, so no contexts to switch");
  fusion_->contexts().request(context);
}

void WalkerNavigator::mark_position(const Eigen::Vector3d& position) { track_.place_at(position); }

void WalkerNavigator::set_heading(double heading_rad) { wanted_heading_rad_ = heading_rad; }

void WalkerNavigator::reset() {
  // Without an aid the new core's heading is arbitrary: keep the last walking direction.
  if (points_ > 0) wanted_heading_rad_ = track_.last().heading_rad;
  start();
}

std::string WalkerNavigator::active_aid() const {
  if (!fusion_) return "";
  const auto& active = fusion_->contexts().active_instances();
  return active.empty() ? "" : active.front();
}

RunSummary WalkerNavigator::summary() const {
  RunSummary s = totals_;
  s.samples = samples_;
  s.pdr = core_->stats();
  s.samples_not_passed = core_->samples_not_recorded();
  s.footfalls = points_;
  s.distance_m = track_.distance_m();
  s.duration_s = last_t_ - first_t_ + s.pdr.timing.time_shift_s;  // across clock jumps
  s.final_position = track_.last().position;
  s.final_heading_deg = track_.last().heading_rad * 180.0 / std::numbers::pi;
  s.mount_yaw_deg = track_.mount_yaw().yaw_rad() * 180.0 / std::numbers::pi;
  s.mount_yaw_strides = track_.mount_yaw().strides_used();
  s.mount_yaw_fixed = track_.mount_yaw().fixed();
  if (options_.config.aiding) s.plugin_files = plugin_file_parameters(*options_.config.aiding, options_.plugin_file_tag);
  return s;
}

}  // namespace pdrnav
