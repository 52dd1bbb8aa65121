#include "pdrnav/live/live_node.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>

#include "pdrnav/common/error.hpp"
#include "pdrnav/common/printable.hpp"
#include "pdrnav/io/sensor_profile_locator.hpp"
#include "pdrnav/io/track_csv_writer.hpp"
#include "pdrnav/live/live_messages.hpp"
#include "pdrnav/pipeline/walker_navigator.hpp"
#include "pdrnav/sdk/plugin_abi.h"

namespace pdrnav::live {

namespace {
using Clock = std::chrono::steady_clock;

// A walker's name as a file name: anything but [A-Za-z0-9._-] becomes '_'.
std::string file_stem(const std::string& name) {
  std::string s = name;
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) c = '_';
  return s == "." || s == ".." ? "_" + s : s;
}
}  // namespace

struct LiveNode::Walker {
  std::string name;
  std::unique_ptr<WalkerNavigator> nav;
  std::unique_ptr<TrackCsvWriter> csv;
  std::uint64_t received = 0, dropped = 0, batches = 0, lost = 0, warnings = 0;
  std::optional<std::uint64_t> last_seq;
  Clock::time_point last_arrival = Clock::now();
  std::string last_warning;
  bool ended = false;  // its stream ended (finish() called): the next sample starts a new core
  bool silent = false; // no sample for live.silent_after_s (said once, and when it comes back)
};

LiveNode::LiveNode(LiveNodeOptions options) : options_(std::move(options)) {
  if (options_.config.origin) frame_.emplace(*options_.config.origin);
  if (!options_.track_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(options_.track_dir, ec);
    if (ec) throw ConfigError("--track-dir " + options_.track_dir + ": " + ec.message());
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& w : options_.config.live.walkers) walker(w.name);
  }
  dds_ = std::make_unique<DdsParticipant>(options_.dds, "node");
  footfall_writer_ = dds_->writer(LiveTopic::footfalls);
  status_writer_ = dds_->writer(LiveTopic::status);
  command_listener_ = std::make_unique<TakingListener<Command>>([this](const Command& c) { on_command(c); });
  command_reader_ = dds_->reader(LiveTopic::commands, command_listener_.get());
  if (options_.subscribe_imu) {
    batch_listener_ = std::make_unique<TakingListener<ImuBatch>>([this](const ImuBatch& b) { on_batch(b); });
    batch_reader_ = dds_->reader(LiveTopic::imu, batch_listener_.get(), options_.imu_qos + "_reader");
  }
}

LiveNode::~LiveNode() {
  try {
    stop();
  } catch (...) {
    // A destructor must not throw; stop() already reported what it could.
  }
  // The readers' listeners point here: the participant goes first.
  dds_.reset();
}

LiveNode::Walker& LiveNode::walker(const std::string& name) {
  auto it = walkers_.find(name);
  if (it != walkers_.end()) return *it->second;
  auto w = std::make_unique<Walker>();
  w->name = name;
  SensorProfile profile = options_.default_profile;
  for (const auto& listed : options_.config.live.walkers)
    if (listed.name == name && !listed.sensor.empty()) profile = load_sensor_profile(listed.sensor, options_.config.source);
  auto sink = options_.warn;
  WalkerOptions wo{options_.config, profile, "", [sink, name](const std::string& line) {
                     const std::string text = line + " (walker " + name + ")";
                     if (sink) {
                       sink(text);
                     } else {
                       std::fprintf(stderr, "%s\n", text.c_str());
                     }
                   },
                   options_.verbose, file_stem(name)};
  w->nav = std::make_unique<WalkerNavigator>(std::move(wo));
  if (!options_.track_dir.empty())
    w->csv = std::make_unique<TrackCsvWriter>((std::filesystem::path(options_.track_dir) / (file_stem(name) + ".csv")).string(),
                                              false, frame_);
  return *walkers_.emplace(name, std::move(w)).first->second;
}

void LiveNode::warn(Walker& w, const std::string& line) {
  ++w.warnings;
  // The operator sees it in the status; the node's log gets the first few of each walker.
  if (w.warnings <= 5 || line != w.last_warning) {
    const std::string text = "pdrnav: warning: walker " + w.name + ": " + line;
    if (options_.warn) {
      options_.warn(text);
    } else {
      std::fprintf(stderr, "%s\n", text.c_str());
    }
  }
  w.last_warning = line;
}

void LiveNode::emit(Walker& w, const TrackPoint& p, std::vector<Footfall>& out) {
  if (w.csv) w.csv->write(p);
  const HeadingFusion* f = w.nav->fusion();
  const FootfallContext c{w.nav->footfalls(), w.nav->track().distance_m(), f && f->contexts().automatic()};
  out.push_back(footfall_message(w.name, p, c, frame_));
}

void LiveNode::push(Walker& w, const std::vector<ImuSample>& samples, std::vector<Footfall>& out) {
  for (const ImuSample& s : samples) {
    if (w.ended) {
      w.nav->reset();  // a walker that comes back after its stream ended: a new core, the track goes on
      w.ended = false;
    }
    ++w.received;
    const TrackPoint* p = nullptr;
    try {
      p = w.nav->push(s);
    } catch (const SampleTimeError& e) {
      ++w.dropped;
      warn(w, std::string("sample dropped: ") + e.what());
      continue;
    }
    if (p) emit(w, *p, out);
  }
  w.last_arrival = Clock::now();
}

void LiveNode::close_stream(Walker& w, std::vector<Footfall>& out) {
  if (w.ended) return;
  if (const TrackPoint* p = w.nav->finish()) emit(w, *p, out);
  w.ended = true;
  if (w.csv) w.csv->flush();
}

void LiveNode::write(const std::vector<Footfall>& out) {
  for (const Footfall& m : out) write_sample(footfall_writer_, m);
}

void LiveNode::reject(const std::string& why) {
  if (batches_rejected_++ > 0 && why == first_rejection_) return;  // counted; said once
  if (first_rejection_.empty()) first_rejection_ = why;
  const std::string text = "pdrnav: warning: a batch ignored (counted): " + why;
  if (options_.warn) {
    options_.warn(text);
  } else {
    std::fprintf(stderr, "%s\n", text.c_str());
  }
}

void LiveNode::on_batch(const ImuBatch& b) {
  std::vector<Footfall> out;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopped_) return;
    const std::string name = b.walker().to_string();
    if (const std::string problem = walker_name_problem(name); !problem.empty()) return reject("a batch with " + problem);
    if (options_.only_listed && !walkers_.count(name)) return;  // another node's walker
    // This runs on a Fast DDS thread: nothing may escape it. A walker that cannot be made
    // (its plugins, its track file) leaves its batches rejected and the node running.
    Walker* found = nullptr;
    try {
      found = &walker(name);
    } catch (const std::exception& e) {
      return reject("walker " + name + ": " + e.what());
    }
    Walker& w = *found;
    ++w.batches;
    if (w.last_seq && b.batch_seq() > *w.last_seq + 1) w.lost += b.batch_seq() - *w.last_seq - 1;
    w.last_seq = b.batch_seq();
    BatchCheck check = check_batch(b);
    if (check.dropped) {
      w.dropped += check.dropped;
      w.received += check.dropped;
      warn(w, std::to_string(check.dropped) + " samples dropped from batch " + std::to_string(b.batch_seq()) + ": " + check.why);
    }
    try {
      push(w, check.samples, out);
      if (b.end_of_stream()) close_stream(w, out);
    } catch (const std::exception& e) {
      warn(w, std::string("batch ") + std::to_string(b.batch_seq()) + ": " + e.what());  // e.g. its track file
    }
  }
  write(out);
}

void LiveNode::feed(const std::string& name, const ImuSample& s) {
  std::vector<Footfall> out;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Walker& w = walker(name);
    push(w, {s}, out);
  }
  write(out);
}

void LiveNode::end_of_stream(const std::string& name) {
  std::vector<Footfall> out;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    close_stream(walker(name), out);
  }
  write(out);
}

void LiveNode::on_command(const Command& c) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (stopped_) return;
  const std::string target = c.walker().to_string();
  // Any participant of the domain may send one: checked like a batch, refused in the log.
  const std::string problem = command_problem(c);
  auto refuse = [&c, this](Walker& w, const std::string& why) {
    warn(w, "command " + std::to_string(c.id()) + " from '" + printable(c.issuer().to_string(), kMaxWalkerName) +
                "' refused: " + why);
  };
  for (auto& [name, w] : walkers_) {
    if (target != "*" && target != name) continue;
    if (!problem.empty()) {
      refuse(*w, problem);
      continue;
    }
    try {
      switch (c.kind()) {
        case CommandKind::SET_CONTEXT: w->nav->request_context(c.text().to_string()); break;
        case CommandKind::MARK_POSITION: w->nav->mark_position({c.x(), c.y(), c.z()}); break;
        case CommandKind::SET_HEADING: w->nav->set_heading(c.heading_rad()); break;
        case CommandKind::RESET: w->nav->reset(); break;
      }
    } catch (const std::exception& e) {
      refuse(*w, e.what());
    }
  }
}

void LiveNode::publish_status() {
  std::vector<WalkerStatus> out;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = Clock::now();
    for (auto& [name, w] : walkers_) {
      // Cheap accessors, not summary(): this runs under the lock that batches wait for.
      const PdrStats pdr = w->nav->core().stats();
      const auto& aids = w->nav->aid_summaries();
      WalkerStatus m;
      m.walker(name);
      m.t(w->nav->last_t());
      m.aligned(w->nav->core().aligned());
      m.samples_received(w->received);
      m.samples_dropped(w->dropped + pdr.timing.duplicate_rows);
      m.batches_lost(w->lost);
      const TimingStats& ts = pdr.timing;
      m.time_faults(ts.time_reversals + ts.gaps + ts.clock_jumps);
      m.footfalls(w->nav->footfalls());
      m.distance_m(w->nav->track().distance_m());
      const double age = w->received ? std::chrono::duration<double>(now - w->last_arrival).count() : -1.0;
      m.last_sample_age_s(age);
      if (age > options_.config.live.silent_after_s && !w->silent) {
        w->silent = true;
        warn(*w, "silent: no sample for " + std::to_string(static_cast<int>(age)) + " s");
      } else if (age >= 0.0 && age <= options_.config.live.silent_after_s && w->silent) {
        w->silent = false;
        warn(*w, "samples again: the track goes on");
      }
      m.last_warning(w->last_warning.substr(0, 255));
      m.warnings(w->warnings);
      if (const HeadingFusion* f = w->nav->fusion()) {
        m.env_context(f->contexts().current());
        m.context_automatic(f->contexts().automatic());
        const std::string active = w->nav->active_aid();
        m.active_aid(active);
        std::string shadow;
        for (std::size_t i = 0; i < f->aids().size(); ++i) {
          const std::string& instance = f->aids()[i]->instance_name();
          const HeadingOutput& o = f->last_outputs()[i];
          if (instance == active) {
            m.aid_status(aids[i].last_status.substr(0, 255));
            m.disturbed((o.flags & PDRNAV_FLAG_DISTURBED) != 0);
          } else if (!aids[i].last_status.empty()) {
            // Shadow instances keep learning (e.g. the magnetometer's calibration indoors).
            shadow += (shadow.empty() ? "" : "; ") + instance + ": " + aids[i].last_status;
          }
        }
        m.calibration(shadow.substr(0, 127));
      }
      out.push_back(std::move(m));
    }
  }
  for (const auto& m : out) write_sample(status_writer_, m);
}

void LiveNode::stop() {
  std::vector<Footfall> out;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopped_) return;
    stopped_ = true;
    for (auto& [name, w] : walkers_) {
      close_stream(*w, out);
      if (w->csv) w->csv->close();
    }
  }
  if (dds_) {
    write(out);
    // Reliable footfalls: let the readers have them before the participant goes.
    footfall_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  }
}

std::vector<WalkerReport> LiveNode::reports() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<WalkerReport> r;
  for (const auto& [name, w] : walkers_) {
    const TrackPoint& p = w->nav->track().last();
    WalkerReport x;
    x.name = name;
    x.samples_received = w->received;
    x.samples_dropped = w->dropped;
    x.batches = w->batches;
    x.batches_lost = w->lost;
    const TimingStats& ts = w->nav->core().stats().timing;
    x.time_reversals = ts.time_reversals;
    x.clock_jumps = ts.clock_jumps;
    x.duplicates = ts.duplicate_rows;
    x.footfalls = w->nav->footfalls();
    x.warnings = w->warnings;
    x.distance_m = w->nav->track().distance_m();
    x.last_t = p.t;
    x.last_x = p.position.x();
    x.last_y = p.position.y();
    x.context = p.context;
    x.last_warning = w->last_warning;
    r.push_back(std::move(x));
  }
  return r;
}

std::uint64_t LiveNode::batches_rejected() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return batches_rejected_;
}

}  // namespace pdrnav::live
