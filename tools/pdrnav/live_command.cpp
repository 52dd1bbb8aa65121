// pdrnav live: a node that hosts walkers on Fast DDS (docs/live.md).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "commands.hpp"
#include "dds_options.hpp"
#include "pdrnav/common/json_provenance.hpp"
#include "pdrnav/common/json_writer.hpp"
#include "pdrnav/config/run_config.hpp"
#include "pdrnav/io/imu_log_reader.hpp"
#include "pdrnav/io/sensor_profile_locator.hpp"
#include "pdrnav/live/live_node.hpp"
#include "pdrnav/live/live_messages.hpp"

namespace pdrnav::cli {

namespace {

struct LiveOptions {
  std::string config, sensor, input, walker = "walker", track_dir, imu_qos = "reliable";
  double duration_s = 0.0;
  bool json = false, verbose = false, no_progress = false, only_listed = false;
  live::DdsOptions dds;
};

void print_reports(const LiveOptions& o, const live::LiveNode& node) {
  const auto reports = node.reports();
  if (o.json) {
    JsonWriter w;
    w.begin_object();
    write_json_provenance(w);
    w.field("command", "live").field("config", o.config).field("domain", o.dds.domain);
    w.field("batches_rejected", node.batches_rejected());
    w.key("walkers").begin_array();
    for (const auto& r : reports)
      w.begin_object()
          .field("name", r.name)
          .field("samples_received", r.samples_received)
          .field("samples_dropped", r.samples_dropped)
          .field("batches", r.batches)
          .field("batches_lost", r.batches_lost)
          .field("time_reversals", r.time_reversals)
          .field("clock_jumps", r.clock_jumps)
          .field("duplicate_samples", r.duplicates)
          .field("footfalls", r.footfalls)
          .field("distance_m", r.distance_m)
          .field("last_t", r.last_t)
          .field("last_x", r.last_x)
          .field("last_y", r.last_y)
          .field("context", r.context)
          .field("warnings", r.warnings)
          .field("last_warning", r.last_warning)
          .end_object();
    w.end_array().end_object();
    std::printf("%s\n", w.str().c_str());
    return;
  }
  std::printf("pdrnav live: %zu walkers on domain %d\n", reports.size(), o.dds.domain);
  for (const auto& r : reports)
    std::printf("%-16s %6llu footfalls %9.1f m  %llu samples (%llu dropped), %llu batches lost%s%s\n", r.name.c_str(),
                static_cast<unsigned long long>(r.footfalls), r.distance_m, static_cast<unsigned long long>(r.samples_received),
                static_cast<unsigned long long>(r.samples_dropped), static_cast<unsigned long long>(r.batches_lost),
                r.last_warning.empty() ? "" : "; last warning: ", r.last_warning.c_str());
}

}  // namespace

void add_live_command(CLI::App& app) {
  auto opt = std::make_shared<LiveOptions>();
  CLI::App* cmd = app.add_subcommand(
      "live", "Run a node that navigates walkers from the network (ImuBatch) or a stream, and publishes their footfalls");
  cmd->add_option("--config", opt->config, "Deployment configuration (YAML); its live: section lists walkers (docs/live.md)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--sensor", opt->sensor,
                  "Sensor profile of walkers the deployment does not give one (ranges, mount yaw); overrides input.sensor");
  cmd->add_option("--input", opt->input,
                  "Navigate one walker from a stream instead of the network: a file, '-' (stdin), a FIFO or a serial device, "
                  "canonical CSV or the sensor's own");
  cmd->add_option("--walker", opt->walker, "With --input: the walker's name on the network")->default_val("walker");
  cmd->add_flag("--only-listed", opt->only_listed,
                "Host only the walkers the deployment lists (live.walkers) and ignore other batches: several nodes on one "
                "domain share a team");
  cmd->add_option("--track-dir", opt->track_dir, "Also write each walker's track CSV there (NAME.csv, flushed every footfall)");
  cmd->add_option("--imu-qos", opt->imu_qos, "IMU batches: reliable (no loss, the sender waits) or best-effort (gaps counted)")
      ->check(CLI::IsMember({"reliable", "best-effort"}));
  cmd->add_option("--duration", opt->duration_s,
                  "Stop after S seconds (default: at SIGINT/SIGTERM; with --input when the input ends)")
      ->check(finite_number())
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", opt->json, "At the end print one JSON object (each walker's figures)");
  cmd->add_flag("--verbose,-v", opt->verbose, "Also print the aids' info lines on stderr");
  cmd->add_flag("--no-progress", opt->no_progress, "Never draw the status line (never drawn when stderr is not a terminal)");
  add_dds_options(cmd, opt->dds);
  cmd->callback([opt]() {
    live::LiveNodeOptions o;
    o.config = load_run_config(opt->config);
    const std::string sensor = opt->sensor.empty() ? o.config.sensor_profile : opt->sensor;
    o.default_profile = load_sensor_profile(sensor, opt->config);
    o.dds = opt->dds;
    o.subscribe_imu = opt->input.empty();
    o.imu_qos = opt->imu_qos == "reliable" ? "imu" : "imu_best_effort";
    o.track_dir = opt->track_dir;
    o.only_listed = opt->only_listed;
    if (o.only_listed && o.config.live.walkers.empty() && opt->input.empty())
      throw CLI::ValidationError("--only-listed", opt->config + " lists no walkers (live.walkers)");
    o.verbose = opt->verbose;
    if (!opt->input.empty()) {
      if (const std::string problem = live::walker_name_problem(opt->walker); !problem.empty())
        throw CLI::ValidationError("--walker", problem);
      o.config.live.walkers.push_back({opt->walker, ""});
    }
    // On a terminal a status line (walkers, footfalls, samples) is redrawn in place at each
    // status period; warnings wipe it first so they stay readable.
    const bool tty = !opt->no_progress && ::isatty(STDERR_FILENO);
    o.warn = [tty](const std::string& line) { std::fprintf(stderr, "%s%s\n", tty ? "\r\033[K" : "", line.c_str()); };
    const double period = o.config.live.status_period_s;
    const bool skip_bad_rows = o.config.skip_bad_rows;
    install_stop_handlers();
    live::LiveNode node(std::move(o));
    const auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    auto next_status = start;
    auto status_due = [&] {
      const auto now = std::chrono::steady_clock::now();
      if (now < next_status) return;
      node.publish_status();
      if (tty) {
        std::uint64_t footfalls = 0, samples = 0;
        const auto reports = node.reports();
        for (const auto& r : reports) {
          footfalls += r.footfalls;
          samples += r.samples_received;
        }
        std::fprintf(stderr, "\r\033[Kpdrnav live: domain %d, %zu walkers, %llu footfalls, %llu samples, %.0f s", opt->dds.domain,
                     reports.size(), static_cast<unsigned long long>(footfalls), static_cast<unsigned long long>(samples),
                     elapsed());
      }
      next_status = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(period));
    };
    if (!opt->input.empty()) {
      ImuLogReaderOptions ro;
      ro.skip_bad_rows = skip_bad_rows;
      ImuLogReader reader(opt->input, load_sensor_profile(sensor, opt->config), ro);
      ImuSample s;
      while (!stop_requested() && reader.next(s)) {
        node.feed(opt->walker, s);
        status_due();
      }
      node.end_of_stream(opt->walker);
    }
    while (!stop_requested() && (opt->duration_s > 0 ? elapsed() < opt->duration_s : opt->input.empty())) {
      status_due();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    node.publish_status();
    node.stop();
    if (tty) std::fprintf(stderr, "\r\033[K");
    print_reports(*opt, node);
  });
}

}  // namespace pdrnav::cli
