// pdrnav_live_bench: how many walkers one `pdrnav live` node keeps up with, at what footfall
// latency, and how much memory a walker costs (docs/benchmarks.md, "Live node").
// A program rather than a Google Benchmark: the node must be a process of its own (pinned to
// one core, measured from /proc), fed over real Fast DDS on loopback like a site's node.
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "child_process.hpp"
#include "pdrnav/common/json_writer.hpp"
#include "pdrnav/io/imu_log_reader.hpp"
#include "pdrnav/io/sensor_profile_locator.hpp"
#include "pdrnav/live/dds_participant.hpp"
#include "pdrnav/live/live_messages.hpp"

namespace {

namespace fs = std::filesystem;
namespace live = pdrnav::live;
namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using pdrnav::ImuSample;

const std::string kWalk32 = std::string(PDRNAV_TEST_DATA_DIR) + "/lord-3dm-gx5-25/SensorConnectData_32.csv.gz";
const std::string kNodeConfig = std::string(PDRNAV_CONFIG_DIR) + "/pdr-only.yaml";
const std::string kProfileFile = std::string(PDRNAV_CONFIG_DIR) + "/dds/pdrnav.xml";

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
std::int64_t now_ns() { return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count(); }

// ---- the walk -------------------------------------------------------------------------------

struct Walk {
  std::vector<ImuSample> samples;
  double period = 0.0;  // log duration plus one sample interval: the time step of one loop
};

Walk load_walk() {
  Walk w;
  pdrnav::ImuLogReader reader(kWalk32, pdrnav::load_sensor_profile("lord-3dm-gx5-25"));
  for (ImuSample s; reader.next(s);) w.samples.push_back(s);
  if (w.samples.size() < 1000) throw std::runtime_error(kWalk32 + ": too short");
  const double span = w.samples.back().t - w.samples.front().t;
  w.period = span + span / static_cast<double>(w.samples.size() - 1);
  return w;
}

// One walker's endless stream: `pad` samples of the walk's initial standstill (1.4 s of rest,
// so the walker still aligns), then walk 32 looped with continuing time. Pads spread over one
// stride spread the walkers' footfalls evenly instead of all landing in the same instant.
class WalkerStream {
 public:
  WalkerStream(const Walk& walk, std::size_t pad) : walk_(&walk), pad_(pad) {
    pad_t_ = walk.samples[pad].t - walk.samples[0].t;
  }
  void next(std::size_t n, std::vector<ImuSample>& out) {
    out.clear();
    const std::size_t len = walk_->samples.size();
    for (std::size_t i = 0; i < n; ++i, ++j_) {
      if (j_ < pad_) {
        out.push_back(walk_->samples[j_]);
        continue;
      }
      const std::uint64_t k = (j_ - pad_) / len;
      ImuSample s = walk_->samples[(j_ - pad_) % len];
      s.t += pad_t_ + static_cast<double>(k) * walk_->period;
      out.push_back(s);
    }
  }

 private:
  const Walk* walk_;
  std::size_t pad_;
  double pad_t_ = 0.0;
  std::uint64_t j_ = 0;
};

// ---- the node process -----------------------------------------------------------------------

// `pdrnav live` pinned to one core (sched_setaffinity before exec: the same as taskset -c).
class NodeProcess {
 public:
  NodeProcess(const std::string& dir, int domain, int cpu, double duration_s, const std::string& dds_profile = "")
      : err_((fs::path(dir) / "node.err").string()),
        process_(arguments(domain, duration_s, dds_profile), (fs::path(dir) / "node.json").string(), err_, cpu),
        pid_(process_.pid()) {}

  // SIGINT: the node closes its walkers and prints its JSON. False if it did not exit in time.
  bool stop(double timeout_s) {
    process_.signal(SIGINT);
    return process_.wait(timeout_s);
  }
  int exit_code() const { return process_.exit_code(); }
  std::string output() const { return process_.output(); }
  std::string errors() const { return read_file(err_); }
  static std::string read_file(const std::string& path) { return pdrnav::testing::ChildProcess::read_file(path); }

  // Resident set (kB), from /proc/PID/status.
  long rss_kb() const {
    std::ifstream in("/proc/" + std::to_string(pid_) + "/status");
    for (std::string line; std::getline(in, line);)
      if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
    return -1;
  }
  // CPU time (user + system) so far, s, from /proc/PID/stat fields 14 and 15.
  double cpu_s() const {
    const std::string stat = read_file("/proc/" + std::to_string(pid_) + "/stat");
    const auto paren = stat.rfind(')');  // the command name may hold spaces
    if (paren == std::string::npos) return -1.0;
    std::istringstream in(stat.substr(paren + 2));
    std::string field;
    unsigned long long utime = 0, stime = 0;
    for (int i = 3; i <= 15 && in >> field; ++i) {
      if (i == 14) utime = std::stoull(field);
      if (i == 15) stime = std::stoull(field);
    }
    return static_cast<double>(utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
  }

 private:
  static std::vector<std::string> arguments(int domain, double duration_s, const std::string& dds_profile) {
    std::vector<std::string> argv = {PDRNAV_CLI, "live", "--config", kNodeConfig, "--sensor", "lord-3dm-gx5-25",
                                     "--domain", std::to_string(domain), "--loopback", "--duration",
                                     std::to_string(duration_s), "--json"};
    if (!dds_profile.empty()) argv.insert(argv.end(), {"--dds-profile", dds_profile});
    return argv;
  }
  std::string err_;
  pdrnav::testing::ChildProcess process_;
  pid_t pid_;
};

// Sum of every `"key":number` in the node's JSON (one per walker).
double json_sum(const std::string& json, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  double sum = 0.0;
  for (auto p = json.find(k); p != std::string::npos; p = json.find(k, p + 1)) sum += std::atof(json.c_str() + p + k.size());
  return sum;
}

// ---- this process: the walkers' publisher and a footfall subscriber -------------------------

std::string walker_name(std::size_t i) {
  char b[24];  // room for any size_t
  std::snprintf(b, sizeof b, "w%04zu", i);
  return b;
}

// Latency = arrival of a footfall - the steady-clock stamp of its walker's most recent batch
// write. A footfall is closed by a sample of a batch already sent; with 100 ms between a
// walker's batches and latencies of milliseconds, that batch is the most recent one.
class FootfallListener : public fdds::DataReaderListener {
 public:
  explicit FootfallListener(std::size_t walkers) : stamps_(walkers) {}
  void on_data_available(fdds::DataReader* reader) override {
    live::Footfall f;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&f, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const std::int64_t now = now_ns();
      footfalls_.fetch_add(1);
      const std::string name = f.walker().to_string();
      const std::size_t i = std::strtoul(name.c_str() + 1, nullptr, 10);
      if (!recording_.load() || i >= stamps_.size()) continue;
      const std::int64_t stamp = stamps_[i].load();
      if (stamp == 0) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      latencies_ms_.push_back(static_cast<double>(now - stamp) * 1e-6);
    }
  }
  void stamp(std::size_t walker) { stamps_[walker].store(now_ns()); }
  void record(bool on) { recording_.store(on); }
  std::uint64_t footfalls() const { return footfalls_.load(); }
  std::vector<double> latencies() {
    std::lock_guard<std::mutex> lock(mutex_);
    return latencies_ms_;
  }

 private:
  std::vector<std::atomic<std::int64_t>> stamps_;
  std::atomic<bool> recording_{false};
  std::atomic<std::uint64_t> footfalls_{0};
  std::mutex mutex_;
  std::vector<double> latencies_ms_;
};

class Publisher {
 public:
  // heartbeat_s > 0: the writer asks for acknowledgments that often (the profile: every 3 s),
  // so a writer whose history is full learns soon that it has room again.
  Publisher(int domain, std::size_t walkers, std::size_t history, double heartbeat_s, const std::string& profile)
      : listener_(walkers), dds_(options(domain, profile), "replay") {
    // The shipped imu_writer allows 4 instances (one replay = one walker): this writer carries
    // every walker, so it takes that profile with room for all of them.
    fdds::DomainParticipant& p = dds_.participant();
    auto* topic = dynamic_cast<fdds::Topic*>(p.lookup_topicdescription(live::topic_name(live::LiveTopic::imu)));
    fdds::Publisher* pub = p.create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    fdds::DataWriterQos q;
    if (!topic || !pub || pub->get_datawriter_qos_from_profile("imu_writer", q) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("DDS: no imu topic or imu_writer profile");
    q.resource_limits().max_instances = static_cast<std::int32_t>(walkers);
    q.resource_limits().max_samples_per_instance = static_cast<std::int32_t>(history);
    q.resource_limits().max_samples = static_cast<std::int32_t>(walkers * history);
    q.resource_limits().allocated_samples = static_cast<std::int32_t>(std::min<std::size_t>(walkers * 2, 4096));
    if (heartbeat_s > 0) {
      q.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(heartbeat_s);
      q.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(60, 0);
    }
    writer_ = pub->create_datawriter(topic, q);
    if (!writer_) throw std::runtime_error("DDS: Fast DDS refused the bench's imu writer");
    reader_ = dds_.reader(live::LiveTopic::footfalls, &listener_);
  }
  bool wait_for_node(double timeout_s) {
    if (!live::wait_for_reader(writer_, timeout_s)) return false;
    // The node's footfall writer too, so no footfall precedes our subscription.
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    fdds::SubscriptionMatchedStatus st;
    while (Clock::now() < end) {
      if (reader_->get_subscription_matched_status(st) == ReturnCode_t::RETCODE_OK && st.current_count > 0) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  bool send(std::size_t walker, const live::ImuBatch& b) {
    listener_.stamp(walker);  // before the write: the latency includes the write itself
    return live::write_sample(writer_, b);
  }
  bool settle(double timeout_s) {
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(timeout_s), 0)) ==
           ReturnCode_t::RETCODE_OK;
  }
  FootfallListener& footfalls() { return listener_; }

 private:
  static live::DdsOptions options(int domain, const std::string& profile) {
    live::DdsOptions o;
    o.domain = domain;
    o.loopback = true;
    o.profile_file = profile.empty() ? kProfileFile : profile;
    return o;
  }
  FootfallListener listener_;  // before dds_: the participant (and its reader) goes first
  live::DdsParticipant dds_;
  fdds::DataWriter* writer_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
};

// The bench stays off the node's core, so the node's figures are its own.
void leave_core(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof(set), &set) != 0 || CPU_COUNT(&set) < 2) return;
  CPU_CLR(cpu, &set);
  ::sched_setaffinity(0, sizeof(set), &set);
}

struct ScratchDir {
  ScratchDir() {
    std::string t = (fs::temp_directory_path() / "pdrnav-live-bench-XXXXXX").string();
    if (!::mkdtemp(t.data())) throw std::runtime_error("mkdtemp failed");
    path = t;
  }
  ~ScratchDir() {
    std::error_code ec;
    if (!keep) fs::remove_all(path, ec);
  }
  std::string path;
  bool keep = false;
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(i, 1, v.size()) - 1];
}

// ---- throughput -----------------------------------------------------------------------------

struct Options {
  std::string mode;
  std::size_t walkers = 200, batch = 20, max = 3200;
  double seconds = 20.0, rate = 200.0, hours = 1.0;
  int cpu = 0, domain = 200;
  bool json = false, skip_history_run = false;
  std::string dds_profile;  // "" = config/dds/pdrnav.xml, for the node and the bench
};

struct ThroughputResult {
  std::size_t walkers = 0;
  std::uint64_t samples_sent = 0, samples_received = 0, write_failures = 0, footfalls = 0, node_footfalls = 0;
  double wall_s = 0.0, cpu_fraction = 0.0, max_lag_ms = 0.0;
  double p50 = NAN, p90 = NAN, p99 = NAN, max = NAN;
  long rss_start_kb = 0, rss_end_kb = 0;
  bool node_ok = false;
  std::string problem;
  bool keeps_up() const {
    return node_ok && samples_received == samples_sent && cpu_fraction < 0.9 && p99 < 50.0 && write_failures == 0;
  }
};

ThroughputResult throughput(const Options& o, const Walk& walk, std::size_t n, int domain) {
  ThroughputResult r;
  r.walkers = n;
  ScratchDir dir;
  NodeProcess node(dir.path, domain, o.cpu, o.seconds + 120.0, o.dds_profile);
  Publisher pub(domain, n, 1000, 0.0, o.dds_profile);
  if (!pub.wait_for_node(30)) {
    r.problem = "the node did not match in 30 s: " + node.errors();
    return r;
  }
  std::vector<WalkerStream> streams;
  const std::size_t stride = 230;  // samples of one stride at 200 Hz (1.15 s)
  for (std::size_t w = 0; w < n; ++w) streams.emplace_back(walk, w * stride / n);
  std::vector<std::uint64_t> seq(n, 0);
  std::vector<ImuSample> part;
  auto send = [&](std::size_t w) {
    streams[w].next(o.batch, part);
    if (!pub.send(w, live::make_batch(walker_name(w), ++seq[w], part))) ++r.write_failures;
    r.samples_sent += part.size();
  };
  // The walkers are created by their first batch; start measuring after that.
  for (std::size_t w = 0; w < n; ++w) send(w);
  pub.settle(30);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  r.rss_start_kb = node.rss_kb();
  const double cpu0 = node.cpu_s();
  pub.footfalls().record(true);
  const auto start = Clock::now();
  const double period = static_cast<double>(o.batch) / o.rate;
  const auto rounds = static_cast<std::uint64_t>(std::llround(o.seconds / period));
  // Walker w's batch k is due at start + k*period + w*period/n: writes spread over the period.
  for (std::uint64_t k = 1; k <= rounds; ++k) {
    for (std::size_t w = 0; w < n; ++w) {
      const auto due = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                                   (static_cast<double>(k - 1) + static_cast<double>(w) / static_cast<double>(n)) * period));
      const auto now = Clock::now();
      if (now < due) {
        std::this_thread::sleep_until(due);
      } else {
        r.max_lag_ms = std::max(r.max_lag_ms, std::chrono::duration<double, std::milli>(now - due).count());
      }
      send(w);
    }
  }
  // The CPU window ends with the last batch (plus the time to take it), not after the
  // acknowledgments, which may wait for a heartbeat period with the node idle.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  r.wall_s = seconds_since(start);
  r.cpu_fraction = (node.cpu_s() - cpu0) / r.wall_s;
  pub.settle(30);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the last footfalls' way back
  r.rss_end_kb = node.rss_kb();
  pub.footfalls().record(false);  // the footfalls SIGINT closes are not latencies
  r.footfalls = pub.footfalls().footfalls();
  const std::vector<double> lat = pub.footfalls().latencies();
  r.p50 = percentile(lat, 50);
  r.p90 = percentile(lat, 90);
  r.p99 = percentile(lat, 99);
  r.max = lat.empty() ? NAN : *std::max_element(lat.begin(), lat.end());
  if (!node.stop(60)) {
    r.problem = "the node did not stop at SIGINT";
    return r;
  }
  const std::string json = node.output();
  r.node_ok = node.exit_code() == 0 && json.find("\"walkers\"") != std::string::npos;
  if (!r.node_ok) r.problem = "node exit " + std::to_string(node.exit_code()) + ": " + node.errors();
  r.samples_received = static_cast<std::uint64_t>(json_sum(json, "samples_received"));
  r.node_footfalls = static_cast<std::uint64_t>(json_sum(json, "footfalls"));
  return r;
}

void put(pdrnav::JsonWriter& w, const ThroughputResult& r) {
  w.begin_object()
      .field("walkers", r.walkers)
      .field("samples_sent", r.samples_sent)
      .field("samples_received", r.samples_received)
      .field("write_failures", r.write_failures)
      .field("wall_s", r.wall_s)
      .field("node_cpu_fraction", r.cpu_fraction)
      .field("footfalls_received", r.footfalls)
      .field("node_footfalls", r.node_footfalls)
      .field("latency_p50_ms", r.p50)
      .field("latency_p90_ms", r.p90)
      .field("latency_p99_ms", r.p99)
      .field("latency_max_ms", r.max)
      .field("publisher_max_lag_ms", r.max_lag_ms)
      .field("node_rss_start_kb", static_cast<std::int64_t>(r.rss_start_kb))
      .field("node_rss_end_kb", static_cast<std::int64_t>(r.rss_end_kb))
      .field("keeps_up", r.keeps_up());
  if (!r.problem.empty()) w.field("problem", r.problem);
  w.end_object();
}

void print(const ThroughputResult& r) {
  std::printf("walkers %zu: sent %llu samples, node received %llu%s; node CPU %.3f of a core over %.1f s\n", r.walkers,
              static_cast<unsigned long long>(r.samples_sent), static_cast<unsigned long long>(r.samples_received),
              r.samples_received == r.samples_sent ? " (all)" : " (MISSING)", r.cpu_fraction, r.wall_s);
  std::printf("  footfalls received %llu (node: %llu); latency p50 %.2f  p90 %.2f  p99 %.2f  max %.2f ms\n",
              static_cast<unsigned long long>(r.footfalls), static_cast<unsigned long long>(r.node_footfalls), r.p50, r.p90,
              r.p99, r.max);
  std::printf("  node VmRSS %.1f MiB at start (walkers created), %.1f MiB at the end; publisher lag max %.1f ms%s\n",
              static_cast<double>(r.rss_start_kb) / 1024.0, static_cast<double>(r.rss_end_kb) / 1024.0, r.max_lag_ms,
              r.write_failures ? ", WRITE FAILURES" : "");
  std::printf("  keeps up: %s\n", r.keeps_up() ? "yes" : "no");
  if (!r.problem.empty()) std::printf("  problem: %s\n", r.problem.c_str());
}

const char* kLatencyNote =
    "latency = footfall arrival - the stamp of its walker's most recent batch write (the batch that closed it: "
    "batches are 100 ms apart, latencies are ms)";

// ---- memory ---------------------------------------------------------------------------------

struct MemoryRun {
  long baseline_kb = 0, created_kb = 0, end_kb = 0;
  std::vector<std::pair<double, long>> samples;  // (log time h, VmRSS kB)
  std::uint64_t sent = 0, received = 0, footfalls = 0;
  double wall_s = 0.0, cpu_s = 0.0;
  std::string problem;
};

// Replays `hours` of log per walker as fast as the node takes it: the reliable writer blocks
// while its history is full of batches the node has not acknowledged. With the profile's 3 s
// heartbeat that wait is mostly idle (and can time out); a 5 ms one keeps the node busy.
MemoryRun memory_run(const Options& o, const Walk& walk, int domain, const std::string& dds_profile) {
  MemoryRun m;
  ScratchDir dir;
  NodeProcess node(dir.path, domain, o.cpu, 24 * 3600.0, dds_profile);
  Publisher pub(domain, o.walkers, 64, 0.005, dds_profile.empty() ? o.dds_profile : dds_profile);
  if (!pub.wait_for_node(30)) {
    m.problem = "the node did not match in 30 s: " + node.errors();
    return m;
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));
  m.baseline_kb = node.rss_kb();  // the node with no walker (matched with this process)
  std::vector<WalkerStream> streams;
  for (std::size_t w = 0; w < o.walkers; ++w) streams.emplace_back(walk, w * 230 / o.walkers);
  std::vector<std::uint64_t> seq(o.walkers, 0);
  std::vector<ImuSample> part;
  auto round = [&] {
    for (std::size_t w = 0; w < o.walkers; ++w) {
      streams[w].next(o.batch, part);
      if (!pub.send(w, live::make_batch(walker_name(w), ++seq[w], part))) m.problem = "a batch write timed out";
      m.sent += part.size();
    }
  };
  round();
  pub.settle(30);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  m.created_kb = node.rss_kb();
  m.samples.emplace_back(0.0, m.created_kb);
  const auto start = Clock::now();
  const double cpu0 = node.cpu_s();
  const double period = static_cast<double>(o.batch) / o.rate;
  const auto rounds_per_check = static_cast<std::uint64_t>(std::llround(600.0 / period));  // 10 min of log
  const auto total = static_cast<std::uint64_t>(std::llround(o.hours * 3600.0 / period));
  for (std::uint64_t k = 1; k < total; ++k) {
    round();
    if (k % rounds_per_check == 0 || k + 1 == total) {
      pub.settle(60);
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      m.samples.emplace_back(static_cast<double>(k + 1) * period / 3600.0, node.rss_kb());
      if (!o.json)
        std::fprintf(stderr, "  %.2f h of log: VmRSS %.1f MiB (%.0f s)\n", m.samples.back().first,
                     static_cast<double>(m.samples.back().second) / 1024.0, seconds_since(start));
    }
  }
  m.wall_s = seconds_since(start);
  m.cpu_s = node.cpu_s() - cpu0;
  m.end_kb = m.samples.back().second;
  if (!node.stop(120)) {
    m.problem = "the node did not stop at SIGINT";
    return m;
  }
  const std::string json = node.output();
  if (node.exit_code() != 0) m.problem = "node exit " + std::to_string(node.exit_code()) + ": " + node.errors();
  m.received = static_cast<std::uint64_t>(json_sum(json, "samples_received"));
  m.footfalls = static_cast<std::uint64_t>(json_sum(json, "footfalls"));
  return m;
}

// The shipped profiles with the footfall writer's history cut to 1 per walker: the same node
// without the by-design track history, to tell that part of the growth from the rest.
std::string profile_without_footfall_history(const std::string& dir) {
  std::string xml = NodeProcess::read_file(kProfileFile);
  const auto begin = xml.find("<data_writer profile_name=\"footfalls_writer\">");
  const auto end = begin == std::string::npos ? begin : xml.find("</data_writer>", begin);
  if (end == std::string::npos) return "";
  std::string block = xml.substr(begin, end - begin);
  int replaced = 0;
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"<depth>20000</depth>", "<depth>1</depth>"},
                                 {"<max_samples_per_instance>20000</max_samples_per_instance>",
                                  "<max_samples_per_instance>1</max_samples_per_instance>"}}) {
    const auto p = block.find(from);
    if (p == std::string::npos) continue;
    block.replace(p, from.size(), to);
    ++replaced;
  }
  if (replaced != 2) return "";
  xml.replace(begin, end - begin, block);
  const std::string file = (fs::path(dir) / "pdrnav-no-footfall-history.xml").string();
  std::ofstream(file) << xml;
  return file;
}

void put(pdrnav::JsonWriter& w, const MemoryRun& m) {
  w.begin_object()
      .field("baseline_rss_kb", static_cast<std::int64_t>(m.baseline_kb))
      .field("created_rss_kb", static_cast<std::int64_t>(m.created_kb))
      .field("end_rss_kb", static_cast<std::int64_t>(m.end_kb))
      .field("samples_sent", m.sent)
      .field("samples_received", m.received)
      .field("footfalls", m.footfalls)
      .field("wall_s", m.wall_s)
      .field("node_cpu_s", m.cpu_s);
  w.key("rss_kb_by_log_hour").begin_array();
  for (const auto& [h, kb] : m.samples) w.begin_array().value(h).value(static_cast<std::int64_t>(kb)).end_array();
  w.end_array();
  if (!m.problem.empty()) w.field("problem", m.problem);
  w.end_object();
}

int memory(const Options& o, const Walk& walk) {
  const auto n = static_cast<double>(o.walkers);
  if (!o.json) std::fprintf(stderr, "memory: %zu walkers x %.2f h of log, shipped profiles\n", o.walkers, o.hours);
  const MemoryRun full = memory_run(o, walk, o.domain, o.dds_profile);
  std::optional<MemoryRun> bare;
  ScratchDir dir;
  if (!o.skip_history_run) {
    const std::string profile = profile_without_footfall_history(dir.path);
    if (!profile.empty()) {
      if (!o.json) std::fprintf(stderr, "memory: again with the footfall writer's history cut to 1 per walker\n");
      bare = memory_run(o, walk, std::min(o.domain + 1, 230), profile);
    }
  }
  const double per_walker_kb = static_cast<double>(full.created_kb - full.baseline_kb) / n;
  const double per_walker_end_kb = static_cast<double>(full.end_kb - full.baseline_kb) / n;
  const double growth_kb = static_cast<double>(full.end_kb - full.created_kb);
  const bool ok = full.problem.empty() && full.received == full.sent && (!bare || bare->problem.empty());
  double history_kb = NAN, bytes_per_footfall = NAN;
  if (bare && bare->problem.empty()) {
    history_kb = growth_kb - static_cast<double>(bare->end_kb - bare->created_kb);
    bytes_per_footfall = full.footfalls ? history_kb * 1024.0 / static_cast<double>(full.footfalls) : NAN;
  }
  if (o.json) {
    pdrnav::JsonWriter w;
    w.begin_object().field("mode", "memory").field("walkers", o.walkers).field("hours", o.hours);
    w.field("rss_per_walker_kb", per_walker_kb).field("rss_per_walker_end_kb", per_walker_end_kb);
    w.field("growth_kb", growth_kb).field("growth_per_walker_hour_kb", growth_kb / n / o.hours);
    w.field("footfall_history_kb", history_kb).field("bytes_per_footfall", bytes_per_footfall);
    w.key("shipped");
    put(w, full);
    if (bare) {
      w.key("footfall_history_1");
      put(w, *bare);
    }
    w.field("ok", ok).end_object();
    std::printf("%s\n", w.str().c_str());
  } else {
    std::printf("memory: %zu walkers x %.2f h of log (%.0f s wall, node CPU %.0f s); node received %llu of %llu samples\n",
                o.walkers, o.hours, full.wall_s, full.cpu_s, static_cast<unsigned long long>(full.received),
                static_cast<unsigned long long>(full.sent));
    std::printf("  node VmRSS: no walker %.1f MiB, walkers created %.1f MiB, after %.2f h %.1f MiB\n",
                static_cast<double>(full.baseline_kb) / 1024.0, static_cast<double>(full.created_kb) / 1024.0, o.hours,
                static_cast<double>(full.end_kb) / 1024.0);
    std::printf("  RSS per walker: %.0f kB when created, %.0f kB after %.2f h\n", per_walker_kb, per_walker_end_kb, o.hours);
    std::printf("  growth over the run: %.1f MiB (%.0f kB per walker-hour), %llu footfalls\n", growth_kb / 1024.0,
                growth_kb / n / o.hours, static_cast<unsigned long long>(full.footfalls));
    if (bare) {
      std::printf("  with the footfall history cut to 1: growth %.1f MiB\n",
                  static_cast<double>(bare->end_kb - bare->created_kb) / 1024.0);
      std::printf("  footfall writer history (transient local, up to 20000 per walker, by design): %.1f MiB, "
                  "about %.0f bytes per footfall\n",
                  history_kb / 1024.0, bytes_per_footfall);
    }
    if (!full.problem.empty()) std::printf("  problem: %s\n", full.problem.c_str());
    if (bare && !bare->problem.empty()) std::printf("  problem (history 1): %s\n", bare->problem.c_str());
  }
  return ok ? 0 : 1;
}

// ---- command line ---------------------------------------------------------------------------

const char* kHelp = R"(pdrnav_live_bench: one `pdrnav live` node (pinned to a core) fed walk 32 by many walkers
over Fast DDS on loopback (docs/benchmarks.md, "Live node").

  pdrnav_live_bench throughput --walkers N --seconds S [--batch 20] [--rate 200] [--cpu 0]
      N walkers in real time; node CPU (fraction of one core), samples it received,
      footfall latency p50/p90/p99/max, node VmRSS. Keeps up: every sample received,
      CPU < 0.9 of a core, p99 < 50 ms.
  pdrnav_live_bench scan [--max 3200] [--seconds 20]
      throughput at N = 50, 100, 200, 400, ... until it no longer keeps up.
  pdrnav_live_bench memory --walkers N --hours H [--skip-history-run]
      H hours of log per walker as fast as the node takes it, VmRSS every 10 min of log;
      then again with the footfall writer's history cut to 1, to tell its part.

  --json          one JSON object on stdout
  --domain D      DDS domain id (default 200; scan uses D, D+1, ...; memory D and D+1)
  --cpu C         the node's core (default 0); the bench runs on the others
  --dds-profile F Fast DDS profiles for the node and the bench (default config/dds/pdrnav.xml;
                  memory's second run always cuts the shipped file's footfall history)
)";

bool parse(int argc, char** argv, Options& o) {
  if (argc < 2) return false;
  o.mode = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--json") o.json = true;
    else if (a == "--skip-history-run") o.skip_history_run = true;
    else if (a == "--walkers") o.walkers = std::stoul(value());
    else if (a == "--seconds") o.seconds = std::stod(value());
    else if (a == "--batch") o.batch = std::stoul(value());
    else if (a == "--rate") o.rate = std::stod(value());
    else if (a == "--cpu") o.cpu = std::stoi(value());
    else if (a == "--max") o.max = std::stoul(value());
    else if (a == "--hours") o.hours = std::stod(value());
    else if (a == "--domain") o.domain = std::stoi(value());
    else if (a == "--dds-profile") o.dds_profile = fs::absolute(value()).string();
    else throw std::invalid_argument("unknown option " + a);
  }
  if (o.walkers < 1 || o.batch < 1 || o.batch > live::kMaxBatch || o.rate <= 0 || o.seconds <= 0 || o.hours <= 0)
    throw std::invalid_argument("--walkers, --batch (1..256), --rate, --seconds and --hours must be positive");
  return o.mode == "throughput" || o.mode == "scan" || o.mode == "memory";
}

int run(const Options& o) {
  leave_core(o.cpu);
  const Walk walk = load_walk();
  if (o.mode == "memory") return memory(o, walk);
  if (o.mode == "throughput") {
    const ThroughputResult r = throughput(o, walk, o.walkers, o.domain);
    if (o.json) {
      pdrnav::JsonWriter w;
      w.begin_object().field("mode", "throughput").field("latency_method", kLatencyNote).key("result");
      put(w, r);
      w.end_object();
      std::printf("%s\n", w.str().c_str());
    } else {
      print(r);
      std::printf("  (%s)\n", kLatencyNote);
    }
    return r.node_ok && r.samples_received == r.samples_sent ? 0 : 1;
  }
  std::vector<ThroughputResult> results;
  std::size_t best = 0;
  int domain = o.domain;
  for (std::size_t n = 50; n <= o.max; n *= 2) {
    results.push_back(throughput(o, walk, n, std::min(domain++, 230)));
    if (!o.json) print(results.back());
    std::fflush(stdout);
    if (!results.back().keeps_up()) break;
    best = n;
  }
  if (o.json) {
    pdrnav::JsonWriter w;
    w.begin_object().field("mode", "scan").field("latency_method", kLatencyNote).key("steps").begin_array();
    for (const auto& r : results) put(w, r);
    w.end_array().field("largest_keeping_up", best).end_object();
    std::printf("%s\n", w.str().c_str());
  } else {
    std::printf("largest N that keeps up: %zu\n", best);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    for (int i = 1; i < argc; ++i)
      if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
        std::printf("%s", kHelp);
        return 0;
      }
    if (!parse(argc, argv, o)) {
      std::fprintf(stderr, "%s", kHelp);
      return 2;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdrnav_live_bench: %s\n", e.what());
    return 2;
  }
  try {
    return run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdrnav_live_bench: %s\n", e.what());
    return 1;
  }
}
