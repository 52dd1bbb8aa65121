// pdrnav command-line entry point.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>

#include "commands.hpp"
#include "pdrnav/version.hpp"

namespace {
constexpr int kUsageError = 2;
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pdrnav: foot-mounted pedestrian dead reckoning (zero-velocity aided INS)"};
  app.set_version_flag("--version", std::string(pdrnav::kVersion));
  app.require_subcommand(1);
  app.footer(
      "Exit status: 0 success; 1 a runtime or input error (one line on stderr: file:line or the config key path); "
      "2 a usage error (an unknown option, a missing or invalid argument).\nEach command: pdrnav COMMAND --help.");
  // One line for a usage error too, like every other error (CLI11 adds a second, "Run with
  // --help for more information.").
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return std::string("pdrnav: usage error: ") + e.what() + " (see --help)\n";
  });
  pdrnav::cli::add_run_command(app);
  pdrnav::cli::add_evaluate_command(app);
  pdrnav::cli::add_bench_command(app);
  pdrnav::cli::add_convert_command(app);
  pdrnav::cli::add_plugins_command(app);
  pdrnav::cli::add_igrf_command(app);
  pdrnav::cli::add_simulate_command(app);
  pdrnav::cli::add_calibrate_command(app);
  pdrnav::cli::add_config_command(app);
  pdrnav::cli::add_plot_command(app);
  pdrnav::cli::add_export_command(app);
  pdrnav::cli::add_live_command(app);
  pdrnav::cli::add_replay_command(app);
  pdrnav::cli::add_console_command(app);
  pdrnav::cli::add_command_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are parse "errors" that succeed; every other one is a usage error,
    // exit 2 as for any Unix tool (CLI11's own codes, 105-109, mean nothing to a script).
    const int code = app.exit(e);
    return code == 0 ? 0 : kUsageError;
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "pdrnav: error: %s\n", e.what());
    return 1;
  }
  // A summary or a track that never reached its reader (a full disk, a closed pipe, a file
  // on /dev/full) is a failed command, not a success.
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::fprintf(stderr, "pdrnav: error: writing standard output failed: %s\n",
                 errno ? std::strerror(errno) : "I/O error");
    return 1;
  }
  return 0;
}
