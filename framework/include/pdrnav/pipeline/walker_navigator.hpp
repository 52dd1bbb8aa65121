#pragma once
// One walker's navigation, sample in, track point out: PDR core -> footfall -> heading fusion
// (aids, context) -> track. Both drivers use it: the file replay (`pdrnav run`,
// run_job.hpp) and the live node (`pdrnav live`, one per walker), so a log gives the same
// track through either. It owns no input or output; the driver reads samples and writes rows.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "pdrnav/aiding/heading_fusion.hpp"
#include "pdrnav/config/run_config.hpp"
#include "pdrnav/core/pdr_core.hpp"
#include "pdrnav/io/sensor_profile.hpp"
#include "pdrnav/pipeline/run_summary.hpp"
#include "pdrnav/track/track_builder.hpp"

namespace pdrnav {

// The PDR parameters implied by a config and a sensor profile (e.g. the gyro range).
PdrParameters effective_pdr_parameters(const RunConfig& config, const SensorProfile& profile);

struct WalkerOptions {
  RunConfig config;
  SensorProfile profile = SensorProfile::canonical();
  // Context commands for a replay, "0:outdoor,600:indoor,..." (s from the first sample).
  std::string context_timeline;
  // Where plugin log lines and load warnings go, one whole line each ("pdrnav: warning: ...";
  // empty: stderr).
  std::function<void(const std::string&)> warn;
  bool verbose = false;  // pass the plugins' info lines too
  // A node hosting several walkers names each one's plugin files after it
  // (heading_aid_loader.hpp: file_tag); "" = the files as the config names them.
  std::string plugin_file_tag;
};

class WalkerNavigator {
 public:
  // Loads the aids and the classifier of the config (plugins fork their isolated children
  // here, so a multi-threaded driver creates navigators before it starts threads).
  explicit WalkerNavigator(WalkerOptions options);
  ~WalkerNavigator();
  WalkerNavigator(const WalkerNavigator&) = delete;
  WalkerNavigator& operator=(const WalkerNavigator&) = delete;

  // One sample; the new track point when it closed a footfall, else nullptr (valid until the
  // next call). Throws SampleTimeError on a time the core cannot take.
  const TrackPoint* push(const ImuSample& s);
  // The end of the input: the footfall of a stance still open, if any.
  const TrackPoint* finish();

  // Called at each footfall after the fusion, before push() returns (e.g. the aid log).
  using FootfallObserver = std::function<void(const Footfall&, const HeadingFusion&)>;
  void observe_footfalls(FootfallObserver observer) { observer_ = std::move(observer); }

  // Operator commands (live). A context applies at the next footfall ("auto": back to the
  // classifier); throws ConfigError for a context the deployment does not know, or without
  // heading aiding (then there are no contexts).
  void request_context(const std::string& context);
  // The walker is at `position` now (ENU, m): the track continues from there.
  void mark_position(const Eigen::Vector3d& position);
  // The walker walks towards heading_rad (compass, clockwise from north) now: the following
  // steps are turned by the difference.
  void set_heading(double heading_rad);
  // Restarts the navigation (a new core, aligned at the next stance; new aids): the track goes
  // on from its last point with its distance.
  void reset();

  const PdrCore& core() const { return *core_; }
  const HeadingFusion* fusion() const { return fusion_.get(); }
  const TrackBuilder& track() const { return track_; }
  std::uint64_t footfalls() const { return points_; }
  std::uint64_t samples() const { return samples_; }
  double first_t() const { return first_t_; }
  double last_t() const { return last_t_; }
  // The active instance and its last status, "" without aiding.
  std::string active_aid() const;

  // What each aid said so far, in the order of fusion()->aids() (cheap: no copy; the live
  // node's status reads it every period).
  const std::vector<AidSummary>& aid_summaries() const { return totals_.aid_summaries; }

  // The run's summary so far, its PDR, aid, classifier and track figures; the driver adds
  // what the input said (rows skipped, timing of the reader, wall time).
  RunSummary summary() const;

 private:
  void start();
  const TrackPoint* on_footfall();

  WalkerOptions options_;
  std::vector<ContextCommand> timeline_;
  std::unique_ptr<PdrCore> core_;
  std::unique_ptr<HeadingFusion> fusion_;
  TrackBuilder track_;
  FootfallObserver observer_;
  RunSummary totals_;            // aid, classifier and context figures (across resets)
  std::uint64_t samples_ = 0, points_ = 0;
  double first_t_ = 0.0, last_t_ = 0.0;
  double heading_offset_rad_ = 0.0;           // set_heading(): added to the fused correction
  // The first absolute heading after this much walking in the relative frame is worth a
  // warning (RunSummary::late_absolute).
  static constexpr double kLateAbsoluteM = 50.0;
  bool was_absolute_ = false;
  double last_total_ = 0.0;  // the track's heading correction at the previous footfall
  std::optional<double> wanted_heading_rad_;  // set_heading() due at the next footfall
  std::optional<std::string> pending_context_;  // a command made before the fusion existed
};

}  // namespace pdrnav
