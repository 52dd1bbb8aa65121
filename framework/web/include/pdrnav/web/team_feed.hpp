#pragma once
// The browser console's picture of the team (docs/console.md, "Events"): what the page has to
// draw, kept as ready-to-send Server-Sent Events. The console's loop calls update() a few
// times a second; it pulls only what changed from the TeamWatcher (new footfalls since the
// feed's own cursors), so 50 walkers' whole tracks are never copied per update. A browser that
// connects gets snapshot() (every walker with its whole track) and then every event after it.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "pdrnav/geo/local_geodetic_frame.hpp"
#include "pdrnav/live/team_watcher.hpp"

namespace pdrnav::web {

// A footfall as the page's POINT, [step, x, y, z, heading_deg, sigma_horizontal_m, t] (mm,
// 0.1 deg: finer than any pixel, and a 20,000-footfall track stays under 1 MB), appended to
// `out` after a comma unless `out` is empty. False, and nothing appended, for a footfall with
// a value that is not finite: NaN is not JSON, and one would make the page drop every event
// that holds it, its snapshots included. Public so a footfall off the wire can be fuzzed.
bool append_point(std::string& out, const live::Footfall& f);

class TeamFeed {
 public:
  // status_period_s: a status event at least this often (ages and silence move on their own).
  // batch_period_s: changes are sent at most this often, as one footfalls event and one
  // status event (50 walkers at 10x speed are 1000 footfalls a second: batches, not a stream
  // of tiny events). ring_events: what a slow page may lag behind before it gets a snapshot
  // again (200 events: 10 s of a busy team).
  explicit TeamFeed(double status_period_s = 1.0, double batch_period_s = 0.1, std::size_t ring_events = 200);

  // One thread only (the console's loop).
  void update(const live::TeamWatcher& watcher);

  // The SSE text of the whole picture; `seq` is set to the last event it includes.
  std::string snapshot(std::uint64_t& seq) const;

  enum class Wait { events, timeout, behind, closed };
  // Appends the SSE text of the events after `seq` to `out` and advances `seq`, waiting up to
  // `timeout` for one. `behind`: the client fell so far behind that events it needs were
  // dropped: send it a snapshot again.
  Wait wait(std::uint64_t& seq, std::string& out, std::chrono::milliseconds timeout) const;

  // Wakes every waiter with `closed` (the server is stopping).
  void close();

  // A walker's last known position (ENU m), for a mark command that gives no height.
  std::optional<double> last_z(const std::string& walker) const;

 private:
  using Clock = std::chrono::steady_clock;
  struct WalkerEntry {
    std::size_t order = 0;
    std::string state;   // WALKER, a JSON object
    std::string points;  // the track: POINT,POINT,... (JSON array body)
    std::optional<double> z;
  };
  void push(std::string event);  // mutex_ held

  double status_period_s_, batch_period_s_;
  std::size_t ring_events_;
  std::map<std::string, live::TeamWatcher::TrackCursor> cursors_;  // update()'s thread only
  std::uint64_t watched_version_ = ~0ULL;                           // update()'s thread only
  Clock::time_point last_status_{}, last_update_{};

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::map<std::string, WalkerEntry> walkers_;
  std::deque<std::string> ring_;  // ring_.back() is event seq_
  std::uint64_t seq_ = 0;
  bool closed_ = false;
};

}  // namespace pdrnav::web
