// `pdrnav plot`: one SVG of one or more tracks over their ground truth (GCPs or simulator
// truth), with the evaluators' figures; the figure itself is plot/TrackPlot.
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "pdrnav/eval/ground_truth.hpp"
#include "pdrnav/eval/sim_truth.hpp"
#include "pdrnav/io/atomic_file_writer.hpp"
#include "pdrnav/io/output_guard.hpp"
#include "pdrnav/plot/plot_input.hpp"
#include "pdrnav/plot/track_plot.hpp"

namespace pdrnav::cli {

namespace {
struct PlotOptions {
  plot::PlotRequest request;
  std::string output;
  std::string title;
  bool json = false;
};
}  // namespace

void add_plot_command(CLI::App& app) {
  auto opt = std::make_shared<PlotOptions>();
  auto* cmd = app.add_subcommand(
      "plot",
      "Draw tracks (from `pdrnav run`) over ground-control points or simulator truth as one SVG: plan view with "
      "start/end marks, contexts and a scale bar, and the error against distance (and heading error against time)");
  cmd->add_option("tracks", opt->request.tracks, "Track CSVs: t,x,y,z,heading_deg,... one row per footfall")
      ->required()
      ->type_name("TRACK.csv");
  auto* truth_group = cmd->add_option_group("truth", "Ground truth to draw and score against (at most one)");
  auto* gcp = truth_group->add_option("--gcp", opt->request.gcp,
                                      "Ground-control points CSV: stride_number,gcp_x_m,gcp_y_m");
  auto* truth = truth_group->add_option("--truth", opt->request.truth_dir,
                                        "Output folder of `pdrnav simulate`: truth.csv, footfalls.csv (meta.json optional)")
                    ->type_name("DIR");
  truth_group->require_option(0, 1);
  cmd->add_option("--stride-times", opt->request.stride_times,
                  "With --gcp: stride times CSV (default: the --gcp name with _GCP.csv replaced by "
                  "_strideIndex_timestamp_gcpX_gcpY.csv)")
      ->needs(gcp);
  cmd->add_option("--align", opt->request.align_m,
                  "With --truth, for runs without absolute heading: rotate each track about its start to the truth's "
                  "direction at the first footfall at least METRES away, as `pdrnav evaluate --align` does")
      ->type_name("METRES")
      ->check(finite_number())
      ->check(CLI::PositiveNumber)
      ->needs(truth);
  cmd->add_option("--output,-o", opt->output,
                  "SVG file to write (whole or not at all; an input is never overwritten); - for standard output")
      ->required()
      ->type_name("F.svg");
  cmd->add_option("--title", opt->title, "Title before the figures (default: the first track's file name)");
  cmd->add_flag("--json", opt->json, "Print what was drawn and the figures as one JSON object");
  cmd->callback([opt] {
    const auto& r = opt->request;
    const bool to_stdout = opt->output == "-";
    if (to_stdout && opt->json) throw std::runtime_error("--json needs --output FILE: the SVG goes to standard output");
    OutputGuard guard;
    for (const auto& t : r.tracks) guard.input("track", t);
    if (!r.gcp.empty()) guard.input("--gcp", r.gcp).input("--stride-times", eval::resolve_stride_times_path(r.gcp, r.stride_times));
    if (!r.truth_dir.empty()) {
      const auto files = eval::sim_truth_files(r.truth_dir);
      guard.input("--truth", files.truth).input("--truth", files.footfalls).input("--truth", files.meta);
    }
    guard.output("--output", opt->output).check();
    const plot::PlotInput input = plot::load_plot_input(r);
    const plot::TrackPlot figure(input, opt->title);
    if (to_stdout) {
      std::cout << figure.svg() << std::flush;
      return;
    }
    write_file_atomically(opt->output, figure.svg());
    if (opt->json) {
      std::cout << plot::to_json(figure.summary(), input, opt->output) << "\n";
    } else {
      std::cout << opt->output << ": " << figure.summary().title << "\n";
    }
  });
}

}  // namespace pdrnav::cli
