// pdrnav replay: publish an IMU log as a live walker (demos, tests, soak; docs/live.md).
#include <chrono>
#include <cstdio>
#include <thread>

#include "commands.hpp"
#include "dds_options.hpp"
#include "pdrnav/common/json_provenance.hpp"
#include "pdrnav/common/json_writer.hpp"
#include "pdrnav/config/run_config.hpp"
#include "pdrnav/io/sensor_profile_locator.hpp"
#include "pdrnav/live/imu_log_publisher.hpp"
#include "pdrnav/live/live_messages.hpp"
#include "progress_bar.hpp"

namespace pdrnav::cli {

namespace {
struct ReplayOptions {
  std::string input, sensor, config, walker, speed = "1", imu_qos = "reliable";
  int batch = 20;
  double wait_s = 10.0;
  bool json = false, no_progress = false;
  live::DdsOptions dds;
};

double parse_speed(const std::string& s) {
  if (s == "max") return 0.0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !(v > 0.0) || !std::isfinite(v))
    throw CLI::ValidationError("--speed", "expected a positive factor (1 = real time, 10) or max, got '" + s + "'");
  return v;
}
}  // namespace

void add_replay_command(CLI::App& app) {
  auto opt = std::make_shared<ReplayOptions>();
  CLI::App* cmd = app.add_subcommand("replay", "Publish an IMU log on DDS as a live walker, at real time or faster");
  cmd->add_option("--input", opt->input, "IMU log: canonical CSV or a sensor's own CSV, optionally .gz; '-' = stdin")->required();
  cmd->add_option("--sensor", opt->sensor, "Sensor profile name or path (default: the config's input.sensor, else canonical)");
  cmd->add_option("--config", opt->config, "A deployment whose input.sensor to use (optional)")->check(CLI::ExistingFile);
  cmd->add_option("--walker", opt->walker, "The walker's name on the network (1 to 64 characters)")->required();
  cmd->add_option("--speed", opt->speed, "1 = real time, 10 = ten times faster, max = as fast as the node takes it")
      ->default_val("1");
  cmd->add_option("--batch", opt->batch, "Samples per ImuBatch")->check(CLI::Range(1, 256))->default_val(20);
  cmd->add_option("--wait", opt->wait_s, "Wait up to S seconds for a node to listen before the first batch (0: do not wait)")
      ->check(finite_number())
      ->check(CLI::NonNegativeNumber)
      ->default_val(10.0);
  cmd->add_option("--imu-qos", opt->imu_qos, "reliable (no loss; the replay waits for the node) or best-effort")
      ->check(CLI::IsMember({"reliable", "best-effort"}));
  cmd->add_flag("--json", opt->json, "Print the summary as one JSON object");
  cmd->add_flag("--no-progress", opt->no_progress, "Never draw the progress bar");
  add_dds_options(cmd, opt->dds);
  cmd->callback([opt]() {
    if (const std::string problem = live::walker_name_problem(opt->walker); !problem.empty())
      throw CLI::ValidationError("--walker", problem);
    const double speed = parse_speed(opt->speed);
    std::string sensor = opt->sensor;
    if (sensor.empty() && !opt->config.empty()) sensor = load_run_config(opt->config).sensor_profile;
    live::ImuLogPublisherOptions o;
    o.input = opt->input;
    o.profile = load_sensor_profile(sensor, opt->config);
    o.walker = opt->walker;
    o.speed = speed;
    o.batch = static_cast<std::size_t>(opt->batch);
    o.wait_s = opt->wait_s;
    o.imu_qos = opt->imu_qos == "reliable" ? "imu" : "imu_best_effort";
    o.dds = opt->dds;
    install_stop_handlers();
    ProgressBar bar("pdrnav replay", !opt->no_progress);
    o.progress = [&bar](double f) { bar.update(f); };
    o.stop = [] { return stop_requested().load(); };
    const live::ImuLogPublisherSummary s = live::publish_imu_log(o);
    bar.done();
    if (opt->json) {
      JsonWriter w;
      w.begin_object();
      write_json_provenance(w);
      w.field("command", "replay")
          .field("input", opt->input)
          .field("walker", opt->walker)
          .field("domain", opt->dds.domain)
          .field("samples", s.samples)
          .field("batches", s.batches)
          .field("write_failures", s.write_failures)
          .field("duration_s", s.duration_s)
          .field("wall_s", s.wall_s)
          .field("matched", s.matched)
          .field("stopped", s.stopped)
          .end_object();
      std::printf("%s\n", w.str().c_str());
    } else {
      std::printf("pdrnav replay: %s as walker %s: %llu samples in %llu batches, %.1f s of log in %.1f s%s\n",
                  opt->input.c_str(), opt->walker.c_str(), static_cast<unsigned long long>(s.samples),
                  static_cast<unsigned long long>(s.batches), s.duration_s, s.wall_s, s.stopped ? " (stopped)" : "");
    }
    if (!s.matched) std::fprintf(stderr, "pdrnav: warning: no node listened within %.0f s; batches may be lost\n", opt->wait_s);
    if (s.write_failures)
      throw std::runtime_error(std::to_string(s.write_failures) + " batches could not be written (DDS refused them)");
  });
}

}  // namespace pdrnav::cli
