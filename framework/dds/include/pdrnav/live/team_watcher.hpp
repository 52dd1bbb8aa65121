#pragma once
// The console's model of a team (docs/live.md): every walker's footfalls and last status as
// they arrive on DDS, and a commands writer. Shared by `pdrnav console` and a browser console.
// The listeners run on Fast DDS threads; snapshot() hands out copies, so a caller never holds
// the lock while it prints, exports or serves them.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "pdrnav/export/track_color.hpp"
#include "pdrnav/live/dds_participant.hpp"
#include "pdrnav/live/idl/pdrnav_live.h"

namespace pdrnav::live {

struct TeamWatcherOptions {
  DdsOptions dds;
  double silent_after_s = 3.0;  // no news, or no samples at the node, for this long: silent
  bool subscribe = true;        // false: commands only (`pdrnav command` needs no tracks)
  std::string issuer;           // Command.issuer; "" = "console:HOST:PID"
};

struct WalkerView {
  std::string name;
  TrackColor color;                    // TrackColor::palette(i), i = order of appearance
  std::vector<Footfall> footfalls;     // by step, each step once; empty unless snapshot(true)
  std::size_t first_footfall = 0;      // index in the whole track of footfalls[0] (snapshot_since)
  std::size_t footfall_count = 0;      // always set: the whole track's
  std::uint64_t track_revision = 0;    // +1 whenever the track changed other than by appending
  double footfall_unix_s = -1.0;       // when the node wrote the last footfall (DDS source time)
  std::optional<Footfall> last_footfall;
  std::optional<WalkerStatus> status;  // the last one
  double since_footfall_s = -1.0;      // console wall time since it arrived; -1 never
  double since_status_s = -1.0;
  bool silent = false;
};

// What both consoles show of a walker.
// How old its news is: since its unit's last sample (the node's status says when), else
// since the last message of any kind; -1 if none.
double news_age_s(const WalkerView& v);
// The context now (the status knows it; a footfall only at its time), and whether the
// classifier chose it (else commanded or fixed).
std::string current_context(const WalkerView& v);
bool context_is_automatic(const WalkerView& v);
double distance_m(const WalkerView& v);

// A footfall into a track kept by step, each step once (out of the watcher so it can be
// tested on its own): appended if it is newer than the last (the usual case, and then true),
// else in its place, once, the newer copy winning, so a node restarted from step 1 replaces
// its old track rather than mixing in (false: the track changed other than by appending).
bool merge_footfall(std::vector<Footfall>& track, const Footfall& f);

class TeamWatcher {
 public:
  // Throws ConfigError as DdsParticipant does.
  explicit TeamWatcher(TeamWatcherOptions options);
  ~TeamWatcher();
  TeamWatcher(const TeamWatcher&) = delete;
  TeamWatcher& operator=(const TeamWatcher&) = delete;

  // Walkers in order of appearance. with_footfalls = false leaves out the tracks (a status
  // line needs only the last footfall; copying 20000 a second per walker is waste).
  std::vector<WalkerView> snapshot(bool with_footfalls = true) const;
  // What a consumer that already holds part of every track needs (a browser feed): each
  // walker's footfalls from index `known[name].count` on, or its whole track (first_footfall
  // 0) if the track's revision is not `known[name].revision` (it changed under the consumer).
  struct TrackCursor {
    std::size_t count = 0;
    std::uint64_t revision = 0;
  };
  std::vector<WalkerView> snapshot_since(const std::map<std::string, TrackCursor>& known) const;
  // +1 at every new footfall or status: cheap "has anything changed" for periodic exports.
  std::uint64_t version() const { return version_.load(); }

  // Sends `c` with issuer and the next id (1, 2, ...) filled in; returns the id. Throws
  // std::runtime_error if Fast DDS refuses the sample.
  std::uint64_t send(const Command& c);
  // Until the commands writer matched a node's reader; false after timeout_s.
  bool wait_for_node(double timeout_s);
  // Nodes' command readers matched now.
  int matched_nodes() const;
  // Until every matched node acknowledged what was sent; false after timeout_s.
  bool wait_for_acknowledgments(double timeout_s);

  int domain() const { return options_.dds.domain; }
  double silent_after_s() const { return options_.silent_after_s; }

 private:
  using Clock = std::chrono::steady_clock;
  struct Walker {
    std::size_t order = 0;
    std::vector<Footfall> footfalls;
    std::optional<WalkerStatus> status;
    std::optional<Clock::time_point> footfall_at, status_at;
    std::uint64_t revision = 0;
    double footfall_unix_s = -1.0;
  };
  std::vector<WalkerView> views(const std::function<std::size_t(const std::string&, const Walker&)>& from) const;

  Walker& walker(const std::string& name);  // mutex_ held
  void on_footfall(const Footfall& f, const fdds::SampleInfo& info);
  void on_status(const WalkerStatus& s);

  TeamWatcherOptions options_;
  mutable std::mutex mutex_;
  std::map<std::string, Walker> walkers_;
  std::atomic<std::uint64_t> version_{0};
  std::atomic<std::uint64_t> next_id_{1};
  std::unique_ptr<TakingListener<Footfall>> footfall_listener_;
  std::unique_ptr<TakingListener<WalkerStatus>> status_listener_;
  // Last: destroyed first, so no listener callback outlives the state it writes to.
  std::unique_ptr<DdsParticipant> dds_;
  fdds::DataWriter* command_writer_ = nullptr;
};

}  // namespace pdrnav::live
