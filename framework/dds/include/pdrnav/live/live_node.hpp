#pragma once
// `pdrnav live`: a node that hosts walkers, each one WalkerNavigator (the same per-walker unit
// as `pdrnav run`), fed by the ImuBatch topic or by a local stream; it publishes each footfall
// as it happens and every walker's status once a period, and obeys commands.
//
// Threads: Fast DDS calls the batch and command listeners on its own threads; one mutex keeps
// the walkers. Messages are written after the lock is released: a listener of this process
// may be called inside write() (intra-process delivery), and it takes the same lock.
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "pdrnav/config/run_config.hpp"
#include "pdrnav/io/sensor_profile.hpp"
#include "pdrnav/live/dds_participant.hpp"
#include "pdrnav/live/live_messages.hpp"
#include "pdrnav/pipeline/run_summary.hpp"

namespace pdrnav {
class WalkerNavigator;
class TrackCsvWriter;
}  // namespace pdrnav

namespace pdrnav::live {

struct LiveNodeOptions {
  RunConfig config;  // the deployment (its live: section lists walkers)
  // For walkers the deployment does not list (or lists without a sensor): input.sensor, or
  // `--sensor`; its ranges and mount yaw are what the node needs, batches are SI already.
  SensorProfile default_profile = SensorProfile::canonical();
  DdsOptions dds;
  bool subscribe_imu = true;      // false: a local stream (--input) is the only input
  std::string imu_qos = "imu";    // reader profile stem: "imu" (reliable) or "imu_best_effort"
  std::string track_dir;          // each walker's track CSV there (NAME.csv, flushed per footfall); "" none
  // Host only the deployment's listed walkers and ignore other batches: several nodes on one
  // domain then share a team (each node its walkers).
  bool only_listed = false;
  std::function<void(const std::string&)> warn;  // whole lines ("pdrnav: warning: ...")
  bool verbose = false;
};

// What a walker did, for the node's exit summary and its status messages.
struct WalkerReport {
  std::string name;
  std::uint64_t samples_received = 0, samples_dropped = 0, batches = 0, batches_lost = 0;
  std::uint64_t time_reversals = 0, clock_jumps = 0, duplicates = 0;  // the core's TimingStats
  std::uint64_t footfalls = 0, warnings = 0;
  double distance_m = 0.0, last_t = 0.0, last_x = 0.0, last_y = 0.0;
  std::string context, last_warning;
};

class LiveNode {
 public:
  // Creates the listed walkers (loading their plugins) before any DDS thread runs, then the
  // participant, writers and readers. Throws ConfigError.
  explicit LiveNode(LiveNodeOptions options);
  ~LiveNode();
  LiveNode(const LiveNode&) = delete;
  LiveNode& operator=(const LiveNode&) = delete;

  // A local stream's sample for `walker` (--input); published like a batch's.
  void feed(const std::string& walker, const ImuSample& s);
  // The walker's input ended: an open stance is closed (its footfall published).
  void end_of_stream(const std::string& walker);
  // Publishes every walker's status (the CLI calls it once a period).
  void publish_status();
  // Stops taking batches and commands; closes open stances (footfalls published) and the
  // track files. Called by the destructor too.
  void stop();

  std::vector<WalkerReport> reports() const;
  std::uint64_t batches_rejected() const;  // batches no walker could take (a bad name)

 private:
  struct Walker;

  Walker& walker(const std::string& name);  // creates it (mutex held)
  void on_batch(const ImuBatch& batch);
  void on_command(const Command& c);
  // With the mutex held: pushes samples, queues footfall messages.
  void push(Walker& w, const std::vector<ImuSample>& samples, std::vector<Footfall>& out);
  void close_stream(Walker& w, std::vector<Footfall>& out);
  void emit(Walker& w, const TrackPoint& p, std::vector<Footfall>& out);
  void warn(Walker& w, const std::string& line);
  void reject(const std::string& why);  // a batch no walker takes (mutex held)
  void write(const std::vector<Footfall>& out);

  LiveNodeOptions options_;
  std::optional<geo::LocalGeodeticFrame> frame_;
  mutable std::mutex mutex_;
  std::map<std::string, std::unique_ptr<Walker>> walkers_;
  std::uint64_t batches_rejected_ = 0;
  std::string first_rejection_;
  bool stopped_ = false;
  std::unique_ptr<DdsParticipant> dds_;
  fdds::DataWriter* footfall_writer_ = nullptr;
  fdds::DataWriter* status_writer_ = nullptr;
  std::unique_ptr<TakingListener<ImuBatch>> batch_listener_;
  std::unique_ptr<TakingListener<Command>> command_listener_;
  fdds::DataReader* batch_reader_ = nullptr;
  fdds::DataReader* command_reader_ = nullptr;
};

}  // namespace pdrnav::live
