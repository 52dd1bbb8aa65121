#pragma once
// Each subcommand lives in its own file and registers itself on the CLI11 app here.
// Commands are thin: they parse options, call the library and print; errors propagate as
// exceptions and main() turns them into one line on stderr and a non-zero exit.
#include <CLI/CLI.hpp>

namespace pdrnav::cli {

void add_run_command(CLI::App& app);
void add_evaluate_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_plugins_command(CLI::App& app);
void add_igrf_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);

}  // namespace pdrnav::cli
