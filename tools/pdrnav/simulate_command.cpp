// pdrnav simulate: a scenario -> a simulated walk with exact ground truth (imu.csv,
// truth.csv, footfalls.csv, meta.json; docs/simulator.md).
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "pdrnav/common/json_provenance.hpp"
#include "pdrnav/geo/site_field.hpp"
#include "pdrnav/io/output_guard.hpp"
#include "pdrnav/sim/scenario.hpp"
#include "pdrnav/sim/simulation_writer.hpp"
#include "pdrnav/sim/walk_simulator.hpp"
#include "progress_bar.hpp"

namespace pdrnav::cli {

namespace {
struct SimulateOptions {
  std::string scenario, output, igrf, sampling;
  std::uint64_t seed = 0;
  double rate = 0.0, dropouts = 0.0;
  bool json = false, ideal = false, no_progress = false;
};
}  // namespace

void add_simulate_command(CLI::App& app) {
  auto opt = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "Simulate a foot-mounted IMU walk with exact ground truth");
  cmd->add_option("--scenario", opt->scenario, "Scenario YAML (config/scenarios/*.yaml)")->required();
  cmd->add_option("--output", opt->output, "Directory for imu.csv, truth.csv, footfalls.csv, meta.json (created; files in it are overwritten)")->required();
  auto* seed = cmd->add_option("--seed", opt->seed, "Seed of the sensor errors and noise (default: the scenario's)");
  auto* rate = cmd->add_option("--rate", opt->rate, "Sample rate, Hz (default: the scenario's, 200)")
                   ->check(finite_number())
                   ->check(CLI::Range(60.0, 1000.0));
  cmd->add_option("--sampling", opt->sampling,
                  "point: rate and specific force at each sample's instant (no anti-alias filter); average: their "
                  "mean over the sample interval, as an oversampling sensor outputs (default: the scenario's imu.sampling, point)")
      ->check(CLI::IsMember({"point", "average"}));
  auto* dropouts = cmd->add_option("--dropouts", opt->dropouts,
                                   "Gaps per minute in imu.csv, as a radio link loses samples (lengths from the "
                                   "scenario's imu.dropouts: mean 0.2 s, at most 1 s; default: the scenario's, 0)")
                       ->check(finite_number())
                       ->check(CLI::Range(0.0, 600.0));
  cmd->add_flag("--ideal", opt->ideal, "Switch every sensor error off (the exact IMU and field)");
  cmd->add_option("--igrf-coeffs", opt->igrf, "IGRF coefficient table (default: the shipped one)");
  cmd->add_flag("--json", opt->json, "Print one JSON object instead of a summary line");
  cmd->add_flag("--no-progress", opt->no_progress, "Never draw the progress bar");
  cmd->callback([opt, seed, rate, dropouts]() {
    OutputGuard guard;
    guard.input("--scenario", opt->scenario).input("--igrf-coeffs", opt->igrf);
    for (const char* f : {"imu.csv", "truth.csv", "footfalls.csv", "meta.json"})
      guard.output("--output", opt->output + "/" + f);
    guard.check();
    sim::SimulationOptions o;
    if (seed->count()) o.seed = opt->seed;
    if (rate->count()) o.rate_hz = opt->rate;
    o.ideal = opt->ideal;
    if (dropouts->count()) o.dropouts_per_minute = opt->dropouts;
    if (!opt->sampling.empty()) o.sampling = sim::imu_sampling_from_name(opt->sampling);  // checked by IsMember
    o.igrf_coefficients = opt->igrf;
    sim::WalkSimulator simulator(sim::Scenario::load(opt->scenario), o);
    ProgressBar bar("pdrnav simulate", !opt->no_progress);
    const auto sum = sim::SimulationWriter::run(simulator, opt->output, [&](double f) { bar.update(f); });
    bar.done();
    if (opt->json) {
      JsonWriter w;
      w.begin_object();
      write_json_provenance(w);
      w.field("command", "simulate").field("scenario", simulator.scenario().name).field("output", opt->output);
      geo::write_site_json(w, &simulator.scenario().site);
      w.field("seed", simulator.seed()).field("rate_hz", simulator.rate_hz()).field("samples", sum.samples);
      w.field("footfalls", sum.footfalls).field("duration_s", sum.duration_s).field("distance_m", sum.distance_m);
      w.field("climb_m", sum.climb_m).field("dropped_samples", sum.dropped_samples).field("wall_s", sum.wall_s).end_object();
      std::cout << w.str() << "\n" << std::flush;
    } else {
      std::printf("wrote %s: %llu samples (%.1f min at %g Hz), %llu footfalls, %.1f m, climb %.1f m, %.2f s\n",
                  opt->output.c_str(), static_cast<unsigned long long>(sum.samples), sum.duration_s / 60.0,
                  simulator.rate_hz(), static_cast<unsigned long long>(sum.footfalls), sum.distance_m, sum.climb_m,
                  sum.wall_s);
    }
  });
}

}  // namespace pdrnav::cli
