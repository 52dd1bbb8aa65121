#include "pdrnav/live/team_watcher.hpp"

#include <unistd.h>

#include <algorithm>
#include <stdexcept>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "pdrnav/live/live_messages.hpp"

namespace pdrnav::live {

namespace {
std::string default_issuer() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  std::string s = std::string("console:") + host + ":" + std::to_string(getpid());
  return s.substr(0, kMaxWalkerName);  // Command.issuer is a string<64>
}

eprosima::fastrtps::Duration_t duration(double s) {
  s = std::max(0.0, s);
  const auto sec = static_cast<std::int32_t>(s);
  return {sec, static_cast<std::uint32_t>((s - sec) * 1e9)};
}
}  // namespace

double news_age_s(const WalkerView& v) {
  if (v.status && v.status->last_sample_age_s() >= 0.0) return v.status->last_sample_age_s() + v.since_status_s;
  if (v.since_footfall_s < 0.0) return v.since_status_s;
  if (v.since_status_s < 0.0) return v.since_footfall_s;
  return std::min(v.since_footfall_s, v.since_status_s);
}

std::string current_context(const WalkerView& v) {
  if (v.status && !v.status->env_context().to_string().empty()) return v.status->env_context().to_string();
  return v.last_footfall ? v.last_footfall->env_context().to_string() : "";
}

bool context_is_automatic(const WalkerView& v) {
  if (v.status && !v.status->env_context().to_string().empty()) return v.status->context_automatic();
  return v.last_footfall && v.last_footfall->context_automatic();
}

double distance_m(const WalkerView& v) {
  if (v.last_footfall) return v.last_footfall->distance_m();
  return v.status ? v.status->distance_m() : 0.0;
}

bool merge_footfall(std::vector<Footfall>& track, const Footfall& f) {
  if (track.empty() || f.step() > track.back().step()) {
    track.push_back(f);
    return true;
  }
  auto it = std::lower_bound(track.begin(), track.end(), f.step(),
                             [](const Footfall& a, std::uint64_t s) { return a.step() < s; });
  if (it != track.end() && it->step() == f.step()) {
    *it = f;
  } else {
    track.insert(it, f);
  }
  return false;
}

TeamWatcher::TeamWatcher(TeamWatcherOptions options) : options_(std::move(options)) {
  if (options_.issuer.empty()) options_.issuer = default_issuer();
  dds_ = std::make_unique<DdsParticipant>(options_.dds, "console");
  command_writer_ = dds_->writer(LiveTopic::commands);
  if (options_.subscribe) {
    footfall_listener_ = std::make_unique<TakingListener<Footfall>>(
        TakingListener<Footfall>::WithInfo([this](const Footfall& f, const fdds::SampleInfo& i) { on_footfall(f, i); }));
    status_listener_ = std::make_unique<TakingListener<WalkerStatus>>([this](const WalkerStatus& st) { on_status(st); });
    dds_->reader(LiveTopic::footfalls, footfall_listener_.get());
    dds_->reader(LiveTopic::status, status_listener_.get());
  }
}

TeamWatcher::~TeamWatcher() {
  // The listeners point here: the participant (and its callbacks) go first.
  dds_.reset();
}

TeamWatcher::Walker& TeamWatcher::walker(const std::string& name) {
  auto it = walkers_.find(name);
  if (it == walkers_.end()) {
    it = walkers_.emplace(name, Walker{}).first;
    it->second.order = walkers_.size() - 1;
  }
  return it->second;
}

void TeamWatcher::on_footfall(const Footfall& f, const fdds::SampleInfo& info) {
  const std::string name = f.walker().to_string();
  if (!walker_name_problem(name).empty()) return;  // no node sends it: not a walker to show
  std::lock_guard<std::mutex> lock(mutex_);
  Walker& w = walker(name);
  w.footfall_at = Clock::now();
  if (merge_footfall(w.footfalls, f)) {
    w.footfall_unix_s = static_cast<double>(info.source_timestamp.to_ns()) * 1e-9;
  } else {
    ++w.revision;  // a late or repeated one (history after a reconnect)
  }
  ++version_;
}

void TeamWatcher::on_status(const WalkerStatus& s) {
  const std::string name = s.walker().to_string();
  if (!walker_name_problem(name).empty()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  Walker& w = walker(name);
  w.status = s;
  w.status_at = Clock::now();
  ++version_;
}

std::vector<WalkerView> TeamWatcher::snapshot(bool with_footfalls) const {
  return views([with_footfalls](const std::string&, const Walker& w) { return with_footfalls ? 0 : w.footfalls.size(); });
}

std::vector<WalkerView> TeamWatcher::snapshot_since(const std::map<std::string, TrackCursor>& known) const {
  return views([&known](const std::string& name, const Walker& w) -> std::size_t {
    const auto it = known.find(name);
    if (it == known.end() || it->second.revision != w.revision) return 0;
    return std::min(it->second.count, w.footfalls.size());
  });
}

std::vector<WalkerView> TeamWatcher::views(
    const std::function<std::size_t(const std::string&, const Walker&)>& from) const {
  std::vector<WalkerView> out;
  const auto now = Clock::now();
  auto since = [now](const std::optional<Clock::time_point>& t) {
    return t ? std::chrono::duration<double>(now - *t).count() : -1.0;
  };
  {
    std::lock_guard<std::mutex> lock(mutex_);
    out.resize(walkers_.size());
    for (const auto& [name, w] : walkers_) {
      WalkerView& v = out[w.order];
      v.name = name;
      v.color = TrackColor::palette(w.order);
      v.first_footfall = from(name, w);
      v.footfalls.assign(w.footfalls.begin() + static_cast<std::ptrdiff_t>(v.first_footfall), w.footfalls.end());
      v.footfall_count = w.footfalls.size();
      v.track_revision = w.revision;
      v.footfall_unix_s = w.footfall_unix_s;
      if (!w.footfalls.empty()) v.last_footfall = w.footfalls.back();
      v.status = w.status;
      v.since_footfall_s = since(w.footfall_at);
      v.since_status_s = since(w.status_at);
    }
  }
  const double limit = options_.silent_after_s;
  for (WalkerView& v : out) {
    // Silent: the node stopped talking about the walker, or talks but gets no samples.
    double age = -1.0;
    for (double a : {v.since_footfall_s, v.since_status_s})
      if (a >= 0.0 && (age < 0.0 || a < age)) age = a;
    // The node's sample age was true when it sent the status: age it since, so silence shows
    // silent_after_s after the last sample, not up to a status period later.
    const bool starved = v.status && v.status->last_sample_age_s() >= 0.0 &&
                         v.status->last_sample_age_s() + v.since_status_s > limit;
    v.silent = age > limit || starved;
  }
  return out;
}

std::uint64_t TeamWatcher::send(const Command& c) {
  Command m = c;
  m.id(next_id_++);
  m.issuer(options_.issuer);
  if (!write_sample(command_writer_, m)) throw std::runtime_error("DDS refused the command (writer history full?)");
  return m.id();
}

bool TeamWatcher::wait_for_node(double timeout_s) { return wait_for_reader(command_writer_, timeout_s); }

int TeamWatcher::matched_nodes() const {
  fdds::PublicationMatchedStatus st;
  return command_writer_->get_publication_matched_status(st) == ReturnCode_t::RETCODE_OK ? st.current_count : 0;
}

bool TeamWatcher::wait_for_acknowledgments(double timeout_s) {
  return command_writer_->wait_for_acknowledgments(duration(timeout_s)) == ReturnCode_t::RETCODE_OK;
}

}  // namespace pdrnav::live
