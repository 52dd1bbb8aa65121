// pdrnav command-line entry point.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>

#include "commands.hpp"
#include "pdrnav/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pdrnav: foot-mounted pedestrian dead reckoning (zero-velocity aided INS)"};
  app.set_version_flag("--version", std::string(pdrnav::kVersion));
  app.require_subcommand(1);
  pdrnav::cli::add_run_command(app);
  pdrnav::cli::add_evaluate_command(app);
  pdrnav::cli::add_bench_command(app);
  pdrnav::cli::add_convert_command(app);
  pdrnav::cli::add_plugins_command(app);
  pdrnav::cli::add_igrf_command(app);
  pdrnav::cli::add_simulate_command(app);
  pdrnav::cli::add_calibrate_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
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
