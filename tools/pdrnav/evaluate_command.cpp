// `pdrnav evaluate`: scores a track against ground-control points or by loop closure.
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "pdrnav/eval/ground_truth.hpp"
#include "pdrnav/eval/report.hpp"
#include "pdrnav/eval/scoring.hpp"
#include "pdrnav/eval/track_file.hpp"

namespace pdrnav::cli {

namespace {
struct EvaluateOptions {
  std::string track;
  std::string gcp;
  std::string stride_times;
  bool loop = false;
  bool json = false;
  double tolerance_s = eval::GcpOptions{}.match_tolerance_s;
};
}  // namespace

void add_evaluate_command(CLI::App& app) {
  auto opt = std::make_shared<EvaluateOptions>();
  auto* cmd = app.add_subcommand(
      "evaluate",
      "Score a track (from `pdrnav run`) against ground-control points or by loop closure");
  cmd->add_option("track", opt->track, "Track CSV: t,x,y,z,heading_deg,... one row per footfall")
      ->required();
  // Exactly one scoring mode.
  auto* mode = cmd->add_option_group("mode", "Ground truth to score against (exactly one)");
  auto* gcp = mode->add_option("--gcp", opt->gcp,
                               "Ground-control points CSV: stride_number,gcp_x_m,gcp_y_m");
  mode->add_flag("--loop", opt->loop, "Loop closure: distance of the track's end from its start");
  mode->require_option(1);
  auto* strides = cmd->add_option(
      "--stride-times", opt->stride_times,
      "Stride times CSV: strideIndex,timestamp,... (default: the --gcp name with _GCP.csv "
      "replaced by _strideIndex_timestamp_gcpX_gcpY.csv)");
  auto* tolerance =
      cmd->add_option("--match-tolerance", opt->tolerance_s,
                      "Seconds within which a footfall counts as a GCP stride's footfall")
          ->capture_default_str()
          ->check(CLI::Range(0.0, 10.0));
  cmd->add_flag("--json", opt->json, "Print one JSON object instead of a table");
  strides->needs(gcp);
  tolerance->needs(gcp);
  cmd->callback([opt] {
    const auto track = eval::read_track_csv(opt->track);
    std::string out;
    if (opt->loop) {
      const auto score = eval::score_loop(track);
      out = opt->json ? eval::to_json(score) + "\n" : eval::format_table(score);
    } else {
      const auto truth = eval::read_gcp_ground_truth(
          opt->gcp, eval::resolve_stride_times_path(opt->gcp, opt->stride_times));
      eval::GcpOptions options;
      options.match_tolerance_s = opt->tolerance_s;
      const auto score = eval::score_gcp(track, truth, options);
      out = opt->json ? eval::to_json(score) + "\n" : eval::format_table(score);
    }
    std::cout << out << std::flush;
  });
}

}  // namespace pdrnav::cli
