#include "pdrnav/web/team_feed.hpp"

#include <cmath>
#include <cstdio>

#include "pdrnav/common/json_writer.hpp"
#include "pdrnav/live/team_tracks.hpp"

namespace pdrnav::web {

namespace {

// A number, or null where NaN/inf would make invalid JSON.
void number_or_null(JsonWriter& w, const char* key, bool have, double v) {
  w.key(key);
  if (have && std::isfinite(v)) {
    w.value(v);
  } else {
    w.null();
  }
}

std::string walker_state(const live::WalkerView& v) {
  JsonWriter w;
  const auto& f = v.last_footfall;
  const auto& s = v.status;
  w.begin_object().field("name", v.name).field("color", v.color.rgb_hex());
  number_or_null(w, "x", f.has_value(), f ? f->x() : 0.0);
  number_or_null(w, "y", f.has_value(), f ? f->y() : 0.0);
  number_or_null(w, "z", f.has_value(), f ? f->z() : 0.0);
  number_or_null(w, "heading_deg", f.has_value(), f ? live::compass_deg(f->heading_rad()) : 0.0);
  number_or_null(w, "sigma_horizontal_m", f.has_value(), f ? f->sigma_horizontal_m() : 0.0);
  w.field("distance_m", live::distance_m(v)).field("footfalls", v.footfall_count);
  w.field("context", live::current_context(v)).field("context_automatic", live::context_is_automatic(v));
  w.field("active_aid", s ? s->active_aid().to_string() : std::string());
  w.field("aid_status", s ? s->aid_status().to_string() : std::string());
  w.field("calibration", s ? s->calibration().to_string() : std::string());
  w.field("disturbed", s && s->disturbed());
  w.field("silent", v.silent);
  const double age = live::news_age_s(v);
  number_or_null(w, "age_s", age >= 0.0, age);
  w.field("warnings", s ? s->warnings() : 0ULL);
  w.field("last_warning", s ? s->last_warning().to_string() : std::string());
  number_or_null(w, "footfall_unix_ms", v.footfall_unix_s > 0.0, std::round(v.footfall_unix_s * 1e3));
  w.end_object();
  return w.str();
}

std::string sse(const char* event, const std::string& data) {
  std::string out;
  out.reserve(data.size() + 32);
  out.append("event: ").append(event).append("\ndata: ").append(data).append("\n\n");
  return out;
}

}  // namespace

bool append_point(std::string& out, const live::Footfall& f) {
  const double heading_deg = live::compass_deg(f.heading_rad());
  for (const double v : {f.x(), f.y(), f.z(), heading_deg, f.sigma_horizontal_m(), f.t()})
    if (!std::isfinite(v)) return false;
  const auto print = [&](char* buf, std::size_t size) {
    return std::snprintf(buf, size, "[%llu,%.3f,%.3f,%.3f,%.1f,%.3f,%.3f]", static_cast<unsigned long long>(f.step()),
                         f.x(), f.y(), f.z(), heading_deg, f.sigma_horizontal_m(), f.t());
  };
  char buf[160];
  const int n = print(buf, sizeof buf);
  if (n < 0) return false;
  if (!out.empty()) out += ',';
  const auto length = static_cast<std::size_t>(n);
  if (length < sizeof buf) {
    out.append(buf, length);
  } else {  // %.3f of 1e300 is 300 digits: printed whole, not cut into invalid JSON
    const std::size_t at = out.size();
    out.resize(at + length + 1);
    print(out.data() + at, length + 1);
    out.resize(at + length);
  }
  return true;
}

TeamFeed::TeamFeed(double status_period_s, double batch_period_s, std::size_t ring_events)
    : status_period_s_(status_period_s),
      batch_period_s_(batch_period_s),
      ring_events_(std::max<std::size_t>(ring_events, 1)) {}

void TeamFeed::update(const live::TeamWatcher& watcher) {
  const auto now = Clock::now();
  if (std::chrono::duration<double>(now - last_update_).count() < batch_period_s_) return;
  const std::uint64_t version = watcher.version();
  const bool status_due = std::chrono::duration<double>(now - last_status_).count() >= status_period_s_;
  if (version == watched_version_ && !status_due) return;
  watched_version_ = version;
  last_update_ = now;

  // Outside the lock: copying what is new, and writing JSON, is the work; the lock only swaps it in.
  const std::vector<live::WalkerView> views = watcher.snapshot_since(cursors_);
  struct Change {
    const live::WalkerView* view;
    bool replace;
    std::string points;
  };
  std::vector<Change> changes;
  std::vector<std::string> states;
  states.reserve(views.size());
  for (const auto& v : views) {
    auto& cursor = cursors_[v.name];
    const bool replace = v.track_revision != cursor.revision || (v.first_footfall == 0 && cursor.count > 0);
    if (replace || !v.footfalls.empty()) {
      Change c{&v, replace, {}};
      for (const auto& f : v.footfalls) append_point(c.points, f);
      changes.push_back(std::move(c));
    }
    cursor = {v.footfall_count, v.track_revision};
    states.push_back(walker_state(v));
  }

  std::string footfalls;
  if (!changes.empty()) {
    footfalls = "{\"seq\":0,\"walkers\":[";  // seq filled in below
    for (std::size_t i = 0; i < changes.size(); ++i) {
      if (i) footfalls += ',';
      footfalls += "{\"name\":" + JsonWriter::quote(changes[i].view->name) +
                   ",\"replace\":" + (changes[i].replace ? "true" : "false") + ",\"points\":[" + changes[i].points + "]}";
    }
    footfalls += "]}";
  }
  std::string status = "{\"seq\":0,\"walkers\":[";
  for (std::size_t i = 0; i < states.size(); ++i) status += (i ? "," : "") + states[i];
  status += "]}";

  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t i = 0; i < views.size(); ++i) {
    WalkerEntry& e = walkers_[views[i].name];
    e.order = i;
    e.state = states[i];
    if (views[i].last_footfall) e.z = views[i].last_footfall->z();
  }
  for (auto& c : changes) {
    std::string& points = walkers_[c.view->name].points;
    if (c.replace) points.clear();
    if (!c.points.empty()) points += (points.empty() ? "" : ",") + c.points;
  }
  auto with_seq = [this](std::string body) {  // "{\"seq\":0," -> the event's own number
    return body.replace(0, 9, "{\"seq\":" + std::to_string(seq_ + 1) + ",");
  };
  if (!footfalls.empty()) push(sse("footfalls", with_seq(std::move(footfalls))));
  push(sse("status", with_seq(std::move(status))));
  last_status_ = now;
  changed_.notify_all();
}

void TeamFeed::push(std::string event) {
  ring_.push_back(std::move(event));
  ++seq_;
  while (ring_.size() > ring_events_) ring_.pop_front();
}

std::string TeamFeed::snapshot(std::uint64_t& seq) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<const std::pair<const std::string, WalkerEntry>*> ordered(walkers_.size());
  for (const auto& entry : walkers_) ordered[entry.second.order] = &entry;
  std::string data = "{\"seq\":" + std::to_string(seq_) + ",\"walkers\":[";
  bool first = true;
  for (const auto* entry : ordered) {
    if (!entry) continue;
    const std::string& state = entry->second.state;  // "{...}": the track goes before its "}"
    data += first ? "" : ",";
    data.append(state, 0, state.size() - 1).append(",\"track\":[").append(entry->second.points).append("]}");
    first = false;
  }
  data += "]}";
  seq = seq_;
  return sse("snapshot", data);
}

TeamFeed::Wait TeamFeed::wait(std::uint64_t& seq, std::string& out, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return closed_ || seq_ > seq; });
  if (closed_) return Wait::closed;
  if (seq_ <= seq) return Wait::timeout;
  const std::uint64_t oldest = seq_ - ring_.size() + 1;  // the seq of ring_.front()
  if (seq + 1 < oldest) return Wait::behind;
  for (std::uint64_t s = seq + 1; s <= seq_; ++s) out += ring_[static_cast<std::size_t>(s - oldest)];
  seq = seq_;
  return Wait::events;
}

void TeamFeed::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  closed_ = true;
  changed_.notify_all();
}

std::optional<double> TeamFeed::last_z(const std::string& walker) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = walkers_.find(walker);
  return it == walkers_.end() ? std::nullopt : it->second.z;
}

}  // namespace pdrnav::web
