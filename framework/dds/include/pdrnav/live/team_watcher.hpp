#pragma once
// The console's model of a team (docs/live.md): every walker's footfalls and last status as
// they arrive on DDS, and a commands writer. Shared by `pdrnav console` and a browser console.
// The listeners run on Fast DDS threads; snapshot() hands out copies, so a caller never holds
// the lock while it prints, exports or serves them.
#include <atomic>
#include <chrono>
#include <cstdint>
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
  std::size_t footfall_count = 0;      // always set
  std::optional<Footfall> last_footfall;
  std::optional<WalkerStatus> status;  // the last one
  double since_footfall_s = -1.0;      // console wall time since it arrived; -1 never
  double since_status_s = -1.0;
  bool silent = false;
};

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
  };

  Walker& walker(const std::string& name);  // mutex_ held
  void on_footfall(const Footfall& f);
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
