#pragma once
// The figure `pdrnav plot` draws, one SVG with its panels stacked:
//  - a title with the file name and the evaluators' figures, a subtitle saying what the
//    track is compared with;
//  - the plan view: every track a coloured polyline (one vertex per footfall) with a start
//    circle and an end square, the truth as a grey line or the GCPs as labelled markers, the
//    track's `context` column as a wide translucent band under it; equal axes (1 m east =
//    1 m north), a metre grid and a scale bar;
//  - the legend (tracks with their figures, truth, marks, contexts);
//  - with GCPs: the error at each GCP against the distance walked;
//    with simulator truth: the position error against the distance walked and the heading
//    error against time, shaded by the true context when the walk has more than one.
// Elements carry classes (track, truth, gcp, start, end, context-band, legend-entry,
// scale-bar, panel) so that scripts and tests can find them.
#include <cstddef>
#include <string>
#include <vector>

#include "pdrnav/plot/plot_input.hpp"

namespace pdrnav::plot {

struct PlottedTrack {
  std::string file;
  std::size_t points = 0;         // vertices of its polyline (= rows)
  std::size_t context_bands = 0;  // runs of one context drawn under it
  std::string figures;            // as the legend shows them
};

// What was drawn.
struct TrackPlotSummary {
  double width = 0.0;   // px
  double height = 0.0;
  std::string title;    // the whole title line
  std::vector<std::string> panels;  // "plan", "error_vs_distance", "heading_error_vs_time", "gcp_error_vs_distance"
  std::vector<PlottedTrack> tracks;
  std::size_t gcp_markers = 0;
  std::size_t truth_points = 0;     // vertices of the truth's polyline
  std::vector<std::string> contexts;  // shaded, in order of first appearance
  std::vector<std::string> legend;    // entry labels
};

class TrackPlot {
 public:
  // title: "" = the first track's file name.
  explicit TrackPlot(const PlotInput& input, const std::string& title = {});

  const std::string& svg() const { return svg_; }
  const TrackPlotSummary& summary() const { return summary_; }

 private:
  std::string svg_;
  TrackPlotSummary summary_;
};

// One track's figures for people: "mean 0.29 % / max 0.44 % of 41.2 m, end 0.12 m" (GCPs,
// truth; with truth also the heading error), or "41.2 m walked, ends 0.3 m from the start".
std::string track_figures(const PlotTrack& track);

// One line for --json: {"output":..,"title":..,"width":..,"height":..,"truth":"gcp"|
// "simulation"|"none","truth_source":..,"panels":[..],"gcp_markers":..,"truth_points":..,
// "contexts":[..],"legend":[..],"tracks":[{"file":..,"rows":..,"points":..,"context_bands":..,
// "figures":..,"distance_m":..,"end_to_start_m":..[,"mean_m":..,"max_m":..,"final_m":..,
// "mean_pct":..,"max_pct":..,"final_pct":..][,"heading_rms_deg":..,"heading_max_deg":..]},..]}
// (distance_m: the truth's with GCPs or truth, else the track's own path).
std::string to_json(const TrackPlotSummary& summary, const PlotInput& input, const std::string& output);

}  // namespace pdrnav::plot
