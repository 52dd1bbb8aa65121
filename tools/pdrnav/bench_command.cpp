// pdrnav bench: throughput of the PDR core alone and of the whole pipeline on a log.
#include <chrono>
#include <cstdio>
#include <memory>
#include <vector>

#include "commands.hpp"
#include "pdrnav/common/json_provenance.hpp"
#include "pdrnav/io/sensor_profile_locator.hpp"
#include "pdrnav/pipeline/run_job.hpp"

namespace pdrnav::cli {

namespace {
struct BenchOptions {
  std::string config, input, sensor;
  double min_time_s = 1.0;
  bool json = false;
};
}  // namespace

void add_bench_command(CLI::App& app) {
  auto opt = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand("bench", "Measure samples/s of the PDR core (in memory) and of the whole run on a log");
  cmd->add_option("--config", opt->config, "Deployment configuration (YAML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--input", opt->input, "IMU log")->required();
  cmd->add_option("--sensor", opt->sensor, "Sensor profile name or path");
  cmd->add_option("--min-time", opt->min_time_s, "Repeat the core until this many seconds have passed")->check(finite_number())->check(CLI::Range(0.0, 600.0));
  cmd->add_flag("--json", opt->json, "Print one JSON object");
  cmd->callback([opt]() {
    RunRequest req;
    req.config = load_run_config(opt->config);
    const std::string sensor = opt->sensor.empty() ? req.config.sensor_profile : opt->sensor;
    req.profile = load_sensor_profile(sensor, opt->config);
    req.input = opt->input;
    // Whole pipeline once (parsing included, no track file).
    const RunSummary whole = run_pipeline(req);

    // Core alone: samples preloaded into memory, replayed until min_time has passed.
    std::vector<ImuSample> samples;
    {
      ImuLogReader reader(req.input, req.profile);
      ImuSample s;
      while (reader.next(s)) samples.push_back(s);
    }
    const PdrParameters params = effective_pdr_parameters(req.config, req.profile);
    std::uint64_t processed = 0, footfalls = 0;
    const auto t0 = std::chrono::steady_clock::now();
    double elapsed = 0.0;
    do {
      PdrCore core(params);
      for (const auto& s : samples) footfalls += core.push(s);
      footfalls += core.finish();
      processed += samples.size();
      elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    } while (elapsed < opt->min_time_s && !samples.empty());
    const double core_rate = elapsed > 0 ? static_cast<double>(processed) / elapsed : 0.0;
    if (opt->json) {
      JsonWriter w;
      w.begin_object();
      write_json_provenance(w);
      w.field("command", "bench").field("config", req.config.source);
      w.field("input", req.input)
          .field("samples", static_cast<std::uint64_t>(samples.size()))
          .field("core_samples_per_s", core_rate)
          .field("pipeline_samples_per_s", whole.samples_per_s)
          .field("footfalls_per_replay", whole.footfalls)
          .end_object();
      std::printf("%s\n", w.str().c_str());
    } else {
      std::printf("input          %s (%zu samples)\n", req.input.c_str(), samples.size());
      std::printf("core alone     %.0f samples/s over %.2f s (%llu replays)\n", core_rate, elapsed,
                  static_cast<unsigned long long>(samples.empty() ? 0 : processed / samples.size()));
      std::printf("whole pipeline %.0f samples/s (parsing included)\n", whole.samples_per_s);
    }
  });
}

}  // namespace pdrnav::cli
