// pdrnav run: replay an IMU log through the pipeline and write the track.
#include <cstdint>
#include <cstdio>
#include <map>
#include <numbers>
#include <memory>
#include <string>

#include "commands.hpp"
#include "pdrnav/geo/local_geodetic_frame.hpp"
#include "pdrnav/geo/site_field.hpp"
#include "pdrnav/io/sensor_profile_locator.hpp"
#include "pdrnav/pipeline/run_job.hpp"
#include "progress_bar.hpp"

namespace pdrnav::cli {

namespace {

using Counts = std::map<std::string, std::uint64_t>;

// "indoor 363, outdoor 130" (footfalls per context).
std::string counts_text(const Counts& counts) {
  std::string line;
  for (const auto& [name, n] : counts) line += (line.empty() ? "" : ", ") + name + " " + std::to_string(n);
  return line;
}

struct RunOptions {
  std::string config, input, sensor, output, context, site, aid_log;
  std::string origin;  // --origin LAT,LON[,ALT_M]
  bool json = false, skip_bad_rows = false, no_progress = false, verbose = false, durable = false;
};

void print_summary(std::FILE* out, const RunRequest& req, const RunSummary& s) {
  std::fprintf(out, "input      %s (%s)\n", req.input.c_str(), req.profile.name.c_str());
  std::fprintf(out, "duration   %.1f s, %llu samples\n", s.duration_s, static_cast<unsigned long long>(s.samples));
  std::fprintf(out, "footfalls  %llu\n", static_cast<unsigned long long>(s.footfalls));
  std::fprintf(out, "distance   %.2f m\n", s.distance_m);
  std::fprintf(out, "final      x %.2f m east, y %.2f m north, z %.2f m up; heading %.1f deg\n", s.final_position.x(),
              s.final_position.y(), s.final_position.z(), s.final_heading_deg);
  std::fprintf(out, "stance     sensor %.3f m above the rolling contact (+- %.3f m, estimated)\n", s.pdr.rolling_height_m,
               s.pdr.rolling_height_sigma_m);
  const double deg = 180.0 / std::numbers::pi;
  const Eigen::Vector3d& bg = s.pdr.gyro_bias_rad_s;
  const Eigen::Vector3d& sg = s.pdr.gyro_bias_sigma_rad_s;
  const Eigen::Vector3d& ba = s.pdr.accel_bias_mps2;
  const Eigen::Vector3d& sa = s.pdr.accel_bias_sigma_mps2;
  std::fprintf(out, "gyro bias  %+.3f %+.3f %+.3f deg/s (+- %.3f %.3f %.3f; body x y z, estimated)\n", bg.x() * deg,
               bg.y() * deg, bg.z() * deg, sg.x() * deg, sg.y() * deg, sg.z() * deg);
  std::fprintf(out, "accel bias %+.3f %+.3f %+.3f m/s^2 (+- %.3f %.3f %.3f; body x y z, estimated)\n", ba.x(), ba.y(), ba.z(),
               sa.x(), sa.y(), sa.z());
  std::fprintf(out, "heading    walking direction = sensor heading %+.1f deg (mount yaw, %s)\n", s.mount_yaw_deg,
               s.mount_yaw_fixed ? "from the sensor profile"
                                 : ("estimated from " + std::to_string(s.mount_yaw_strides) + " strides").c_str());
  std::fprintf(out, "throughput %.0f samples/s (%.3f s wall)\n", s.samples_per_s, s.wall_s);
  if (!req.output.empty() && req.output != "-") std::fprintf(out, "track      %s\n", req.output.c_str());
  if (!s.aids.empty() || s.context_switches) {
    std::string names;
    for (const auto& a : s.aids) names += (names.empty() ? "" : ", ") + a;
    std::fprintf(out, "aiding     %s; %llu context switches; heading aided at %llu footfalls\n",
                 names.empty() ? "no instances" : names.c_str(), static_cast<unsigned long long>(s.context_switches),
                 static_cast<unsigned long long>(s.aided_footfalls));
  }
  for (const auto& a : s.aid_summaries)
    std::fprintf(out, "aid %-6s %llu of %llu footfalls with a heading, %llu flagged disturbed; last: %s\n", a.instance.c_str(),
                 static_cast<unsigned long long>(a.spoke), static_cast<unsigned long long>(a.footfalls),
                 static_cast<unsigned long long>(a.disturbed), a.last_status.c_str());
  if (!s.context_footfalls.empty())
    std::fprintf(out, "contexts   footfalls in %s\n", counts_text(s.context_footfalls).c_str());
  if (!s.classifier.type.empty())
    std::fprintf(out, "classifier %s; proposed %s\n", s.classifier.type.c_str(), counts_text(s.classifier.proposals).c_str());
  for (const auto& [key, path] : s.plugin_files)
    std::fprintf(out, "file       %s: %s (the plugin reads it at the start and may replace it)\n", key.c_str(), path.c_str());
  for (const auto& w : s.warnings) std::fprintf(out, "warning    %s\n", w.c_str());
}

void print_json(std::FILE* out, const RunRequest& req, const RunSummary& s) {
  std::fprintf(out, "%s\n", run_summary_json(req, s).c_str());
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Replay an IMU log through the PDR pipeline and write the track");
  cmd->add_option("--config", opt->config, "Deployment configuration (YAML), e.g. config/pdr-only.yaml")->required()->check(CLI::ExistingFile);
  cmd->add_option("--input", opt->input,
                  "IMU log: canonical CSV or a sensor's own CSV, optionally .gz; '-' = stdin (a pipe or a FIFO works too)")
      ->required();
  cmd->add_option("--sensor", opt->sensor, "Sensor profile name (config/sensors/NAME.yaml) or path; overrides input.sensor");
  cmd->add_option("--output", opt->output, "Track CSV to write, one row per footfall ('-' = stdout); overwritten if it exists. Refused if it is the "
                  "same file as the input, the config or the aid log. Each row is flushed at its footfall, to a file, a pipe or a "
                  "FIFO alike (no --flush needed)")->required();
  cmd->add_option("--context", opt->context,
                  "Context commands for a replay: TIME:CONTEXT,... in s from the first sample, e.g. 0:outdoor,600:indoor; a command "
                  "overrides the config's classifier until TIME:auto hands control back (docs/contexts.md)");
  cmd->add_option("--aid-log", opt->aid_log,
                  "CSV of what every heading aid said at every footfall (heading, sigma, flags, status, values); "
                  "overwritten if it exists");
  cmd->add_option("--site", opt->site,
                  "Where and when, for IGRF-14 declination and field: LAT,LON,ALT_M,DATE (deg, deg, m, YYYY-MM-DD); "
                  "overrides the config's site");
  cmd->add_option("--origin", opt->origin,
                  "The start point on WGS84: LAT,LON[,ALT_M] (deg, deg, m above the ellipsoid, default 0); the track then "
                  "ends with lat_deg,lon_deg,alt_m columns. Overrides the config's origin (never taken from the site)");
  cmd->add_flag("--json", opt->json, "Print the summary as one JSON object");
  cmd->add_flag("--skip-bad-rows", opt->skip_bad_rows, "Skip malformed rows with a counted warning instead of stopping");
  cmd->add_flag("--no-progress", opt->no_progress, "Never draw the progress bar (never drawn for a stream input: its size is unknown)");
  cmd->add_flag("--durable", opt->durable,
                "fsync the track (and the aid log) after every footfall, so a power cut loses at most the footfall in "
                "progress (rows are always flushed to the OS at every footfall)");
  cmd->add_flag("--verbose,-v", opt->verbose, "Also print the aids' info lines (e.g. each background calibration) on stderr");
  cmd->callback([opt]() {
    RunRequest req;
    req.config = load_run_config(opt->config);
    if (opt->skip_bad_rows) req.config.skip_bad_rows = true;
    if (!opt->site.empty()) {
      try {
        req.config.site = geo::parse_site(opt->site);
      } catch (const std::invalid_argument& e) {
        throw CLI::ValidationError("--site", e.what());
      }
    }
    if (!opt->origin.empty()) {
      try {
        req.config.origin = geo::parse_geodetic_point(opt->origin);
      } catch (const std::invalid_argument& e) {
        throw CLI::ValidationError("--origin", e.what());
      }
    }
    const std::string sensor = opt->sensor.empty() ? req.config.sensor_profile : opt->sensor;
    req.profile = load_sensor_profile(sensor, opt->config);
    req.input = opt->input;
    req.output = opt->output;
    req.aid_log = opt->aid_log;
    req.context_timeline = opt->context;
    req.verbose = opt->verbose;
    req.durable = opt->durable;
    ProgressBar bar("pdrnav run", !opt->no_progress);
    req.progress = [&bar](double f) { bar.update(f); };
    req.warn = [&bar](const std::string& line) { bar.log(line); };
    const RunSummary s = run_pipeline(req);
    bar.done();
    // With the track on stdout, the summary goes to stderr.
    std::FILE* out = opt->output == "-" ? stderr : stdout;
    (opt->json ? print_json : print_summary)(out, req, s);
    // Nothing to navigate on is a failed run, not an empty success.
    if (s.found_no_stance())
      throw std::runtime_error(opt->input + ": no stance found in " + std::to_string(s.samples) +
                               " samples: the sensor was never still, nothing tracked");
  });
}

}  // namespace pdrnav::cli
