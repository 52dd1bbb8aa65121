// Throughput of the PDR core (samples in memory) and of the whole pipeline (parsing a 1-hour
// 200 Hz canonical CSV made by repeating a real walk). Release builds only mean anything.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <vector>

#include "pdrnav/aiding/heading_aid_loader.hpp"
#include "pdrnav/aiding/heading_fusion.hpp"
#include "pdrnav/config/run_config.hpp"
#include "pdrnav/io/imu_csv_writer.hpp"
#include "pdrnav/io/imu_log_reader.hpp"
#include "pdrnav/pipeline/run_job.hpp"
#include "pdrnav/sim/simulation_writer.hpp"
#include "pdrnav/sim/walk_simulator.hpp"

namespace {

using namespace pdrnav;

const std::string kWalk = std::string(PDRNAV_TEST_DATA_DIR) + "/lord-3dm-gx5-25/SensorConnectData_32.csv.gz";

SensorProfile lord() { return SensorProfile::load(std::string(PDRNAV_CONFIG_DIR) + "/sensors/lord-3dm-gx5-25.yaml"); }

const std::vector<ImuSample>& walk_samples() {
  static const std::vector<ImuSample> samples = [] {
    std::vector<ImuSample> v;
    ImuLogReader reader(kWalk, lord());
    ImuSample s;
    while (reader.next(s)) v.push_back(s);
    return v;
  }();
  return samples;
}

PdrParameters lord_parameters() {
  return effective_pdr_parameters(load_run_config(std::string(PDRNAV_CONFIG_DIR) + "/pdr-only.yaml"), lord());
}

void BM_PdrCore(benchmark::State& state) {
  const auto& samples = walk_samples();
  const PdrParameters params = lord_parameters();
  std::uint64_t footfalls = 0;
  for (auto _ : state) {
    PdrCore core(params);
    for (const auto& s : samples) footfalls += core.push(s);
    footfalls += core.finish();
    benchmark::DoNotOptimize(footfalls);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(samples.size()));
  state.counters["samples_per_s"] = benchmark::Counter(static_cast<double>(samples.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_PdrCore)->Unit(benchmark::kMillisecond);

// The hour-long canonical CSV, written once per process.
const std::string& hour_csv() {
  static const std::string path = [] {
    const std::string p = (std::filesystem::temp_directory_path() / "pdrnav-bench-hour.csv").string();
    const auto& walk = walk_samples();
    ImuCsvWriter out(p, true);
    const double period = walk.back().t - walk.front().t + 0.005;
    for (int r = 0; r * period < 3600.0; ++r) {
      for (ImuSample s : walk) {
        s.t += r * period;
        out.write(s);
      }
    }
    out.close();
    return p;
  }();
  return path;
}

void BM_RunPipelineHourCanonicalCsv(benchmark::State& state) {
  RunRequest req;
  req.config = load_run_config(std::string(PDRNAV_CONFIG_DIR) + "/pdr-only.yaml");
  req.input = hour_csv();
  req.output = (std::filesystem::temp_directory_path() / "pdrnav-bench-hour-track.csv").string();
  std::uint64_t samples = 0;
  for (auto _ : state) {
    const RunSummary s = run_pipeline(req);
    samples = s.samples;
    benchmark::DoNotOptimize(s.footfalls);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(samples));
  state.counters["samples_per_s"] = benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_RunPipelineHourCanonicalCsv)->Unit(benchmark::kMillisecond)->Iterations(2);

// The host's cost per footfall with two plugins loaded (null and fixed-offset, both through
// the C ABI): footfall -> POD conversion, two plugin calls, output checks, fusion. A stride's
// 200 raw samples are handed over as they are in a real run.
void BM_HeadingHostTwoPluginsPerFootfall(benchmark::State& state) {
  const ConfigNode cfg = ConfigNode::parse(
      "aiding:\n  instances:\n    quiet: {type: \"null\"}\n"
      "    offset: {type: fixed-offset, params: {offset_deg: 2.0, sigma_deg: 1.0}}\n",
      "bench.yaml");
  std::vector<std::string> warnings;
  auto aids = load_heading_aids(cfg.child("aiding"), "", {}, warnings);
  ContextConfig contexts;
  contexts.initial = "outdoor";
  contexts.active["outdoor"] = {"offset", "quiet"};
  HeadingFusion fusion(std::move(aids), ContextManager(contexts));
  const auto& walk = walk_samples();
  std::vector<NavigatedSample> navigated(200);
  for (std::size_t i = 0; i < navigated.size(); ++i) navigated[i].raw = walk[i];
  const std::span<const NavigatedSample> stride(navigated);
  Footfall f;
  f.step = Eigen::Vector3d(0.3, 0.6, 0.0);
  for (auto _ : state) {
    f.t += 1.0;
    ++f.index;
    f.heading_rad = std::fmod(f.heading_rad + 0.01, 6.28);
    benchmark::DoNotOptimize(fusion.on_footfall(f, stride).heading_rad);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_HeadingHostTwoPluginsPerFootfall);

// The magnetometer module's share of the per-sample cost (issue 5: at most 10 %): the whole
// pipeline on the simulated 56-min trail (667,916 samples with magnetometer), PDR-only and
// with the magnetometer plugin (site known, a calibration at the circle, every footfall
// levelled, checked and filtered). Compare the two samples_per_s counters.
const std::string& trail_dir() {
  static const std::string dir = [] {
    const std::string d = (std::filesystem::temp_directory_path() / "pdrnav-bench-trail").string();
    sim::WalkSimulator sim(sim::Scenario::load(std::string(PDRNAV_CONFIG_DIR) + "/scenarios/trail.yaml"));
    sim::SimulationWriter::run(sim, d, {});
    return d;
  }();
  return dir;
}

void run_trail(benchmark::State& state, const std::string& config, bool site) {
  // The config runs from the scratch folder, so its calibration file lands there.
  const std::string local = trail_dir() + "/" + config;
  std::filesystem::copy_file(std::string(PDRNAV_CONFIG_DIR) + "/" + config, local,
                             std::filesystem::copy_options::overwrite_existing);
  const std::string calibration = trail_dir() + "/mag-calibration.yaml";
  RunRequest req;
  req.config = load_run_config(local);
  if (site) req.config.site = geo::parse_site("32.9645,-116.5785,1500,2025-10-01");
  req.input = trail_dir() + "/imu.csv";
  req.output = trail_dir() + "/track.csv";
  req.warn = [](const std::string&) {};
  std::uint64_t samples = 0;
  for (auto _ : state) {
    std::filesystem::remove(calibration);  // each run calibrates at the circle
    const RunSummary s = run_pipeline(req);
    samples = s.samples;
    benchmark::DoNotOptimize(s.footfalls);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(samples));
  state.counters["samples_per_s"] = benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsIterationInvariantRate);
}
void BM_RunPipelineTrailPdrOnly(benchmark::State& state) { run_trail(state, "pdr-only.yaml", false); }
void BM_RunPipelineTrailMagnetometer(benchmark::State& state) { run_trail(state, "outdoor-trail.yaml", true); }
BENCHMARK(BM_RunPipelineTrailPdrOnly)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_RunPipelineTrailMagnetometer)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
