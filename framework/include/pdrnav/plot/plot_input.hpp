#pragma once
// What `pdrnav plot` draws, read and scored: the tracks, and the ground truth (GCPs or the
// simulator's truth) with the evaluators' own scores (eval/scoring.hpp, truth_scoring.hpp),
// so the figure shows exactly what `pdrnav evaluate` reports.
//
// The plan view has one frame, metres east/north:
//  - --truth: the world frame (ENU from the start); with align_m, each track rotated about
//    its start as the truth scoring aligned it;
//  - --gcp: the first track's navigation frame; the GCPs are placed there by that track's
//    alignment (rotation, maybe a mirror, about stride 0), and every further track is turned
//    from its own alignment into the first one's, so all overlay the same markers;
//  - neither: the tracks as they are.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pdrnav/eval/ground_truth.hpp"
#include "pdrnav/eval/scoring.hpp"
#include "pdrnav/eval/track_file.hpp"
#include "pdrnav/eval/truth_scoring.hpp"

namespace pdrnav::plot {

struct PlotRequest {
  std::vector<std::string> tracks;  // track CSVs (`pdrnav run --output`)
  std::string gcp;                  // ground-control points, or ""
  std::string stride_times;         // "" = the file next to the GCPs (eval::resolve_stride_times_path)
  std::string truth_dir;            // `pdrnav simulate` output folder, or ""
  std::optional<double> align_m;    // with truth_dir: eval::TruthOptions::align_min_distance_m
};

enum class TruthKind { none, gcp, simulation };

// Metres east, north in the plan view's frame.
struct PlanPoint {
  double x = 0.0;
  double y = 0.0;
};

struct PlotTrack {
  std::string path;
  std::string label;                  // the file name
  std::vector<eval::TrackRow> rows;
  std::vector<PlanPoint> plan;        // one per row
  eval::LoopScore loop;               // distance walked, end from the start
  std::optional<eval::GcpScore> gcp;  // with --gcp
  std::optional<eval::TruthScore> truth;  // with --truth
};

struct GcpMarker {
  long long stride = 0;
  PlanPoint at;
  double distance_m = 0.0;  // along the GCPs from stride 0
};

struct PlotInput {
  TruthKind kind = TruthKind::none;
  std::string truth_source;           // the GCP file or the truth folder
  std::vector<PlotTrack> tracks;
  std::vector<GcpMarker> gcps;        // --gcp
  std::vector<PlanPoint> truth_path;  // --truth: horizontal path, thinned to steps >= 5 cm
  std::optional<std::uint64_t> seed;  // --truth: the simulation's, if meta.json has it
};

// Reads and scores. Bad input throws InputError naming the file (a track without rows, a
// position too far out to draw, a GCP file or a truth folder that does not parse or cannot
// be scored); at least one track, and not both gcp and truth_dir (std::invalid_argument).
PlotInput load_plot_input(const PlotRequest& request);

}  // namespace pdrnav::plot
