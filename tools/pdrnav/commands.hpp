#pragma once
// Each subcommand lives in its own file and registers itself on the CLI11 app here.
// Commands are thin: they parse options, call the library and print; errors propagate as
// exceptions and main() turns them into one line on stderr and a non-zero exit.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <string>

namespace pdrnav::cli {

// CLI11 reads "nan" and "inf" as numbers and CLI::Range lets NaN through (no comparison with
// it is true): every floating-point option checks this first.
inline CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v)) return "must be a finite number, got '" + s + "'";
        return {};
      },
      "NUMBER");
}

void add_run_command(CLI::App& app);
void add_evaluate_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_plugins_command(CLI::App& app);
void add_igrf_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);
void add_config_command(CLI::App& app);
void add_plot_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_live_command(CLI::App& app);
void add_replay_command(CLI::App& app);
void add_console_command(CLI::App& app);
void add_command_command(CLI::App& app);

}  // namespace pdrnav::cli
