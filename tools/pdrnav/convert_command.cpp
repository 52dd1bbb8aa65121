// pdrnav convert: a sensor's own log -> canonical CSV (optionally repeated end to end, which
// makes long realistic inputs for throughput and memory measurements).
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "pdrnav/io/imu_csv_writer.hpp"
#include "pdrnav/io/imu_log_reader.hpp"
#include "pdrnav/io/output_guard.hpp"
#include "pdrnav/io/sensor_profile_locator.hpp"
#include "progress_bar.hpp"

namespace pdrnav::cli {

namespace {
struct ConvertOptions {
  std::string input, sensor, output;
  int repeat = 1;
  bool no_progress = false;
};
}  // namespace

void add_convert_command(CLI::App& app) {
  auto opt = std::make_shared<ConvertOptions>();
  CLI::App* cmd = app.add_subcommand("convert", "Convert an IMU log to canonical CSV (s, rad/s, m/s^2, uT, body FLU)");
  cmd->add_option("--input", opt->input, "IMU log (.csv or .csv.gz; '-' = stdin)")->required();
  cmd->add_option("--sensor", opt->sensor, "Sensor profile name or path (default: canonical input)");
  cmd->add_option("--output", opt->output,
                  "Canonical CSV to write ('-' = stdout; the summary line then goes to stderr); overwritten if it exists")
      ->required();
  cmd->add_option("--repeat", opt->repeat, "Write the log this many times back to back, times continuing")
      ->check(CLI::Range(1, 100000));
  cmd->add_flag("--no-progress", opt->no_progress, "Never draw the progress bar");
  cmd->callback([opt]() {
    if (opt->input == "-" && opt->repeat > 1) throw CLI::ValidationError("--repeat", "needs a file: stdin can be read only once");
    OutputGuard().input("--input", opt->input).output("--output", opt->output).check();
    const SensorProfile profile = load_sensor_profile(opt->sensor);
    std::unique_ptr<ImuCsvWriter> out;
    ProgressBar bar("pdrnav convert", !opt->no_progress);
    double offset = 0.0, dt = 0.0;
    std::uint64_t rows = 0;
    for (int r = 0; r < opt->repeat; ++r) {
      ImuLogReader reader(opt->input, profile);
      if (!out) out = std::make_unique<ImuCsvWriter>(opt->output, reader.has_mag());
      ImuSample s;
      double first = 0.0, last = 0.0;
      bool any = false;
      while (reader.next(s)) {
        if (!any) first = s.t;
        if (any && dt == 0.0 && s.t > last) dt = s.t - last;
        any = true;
        last = s.t;
        s.t += offset - first;
        out->write(s);
        ++rows;
      }
      offset += (last - first) + dt;
      bar.update(static_cast<double>(r + 1) / opt->repeat);
    }
    out->close();
    bar.done();
    // Not onto the CSV when that is stdout.
    std::fprintf(opt->output == "-" ? stderr : stdout, "wrote %s: %llu samples, %.1f s\n", opt->output.c_str(),
                 static_cast<unsigned long long>(rows), offset);
  });
}

}  // namespace pdrnav::cli
