#include "pdrnav/plot/plot_input.hpp"

#include <cmath>
#include <filesystem>
#include <numbers>
#include <stdexcept>

#include "pdrnav/common/error.hpp"
#include "pdrnav/eval/sim_truth.hpp"

namespace pdrnav::plot {

namespace {

// Far enough for any walk, near enough that pixel arithmetic stays exact.
constexpr double kMaxPlotCoordinate_m = 1e7;
constexpr double kMaxPlotTime_s = 1e12;
constexpr double kTruthStep_m = 0.05;

PlotTrack read_track(const std::string& path) {
  PlotTrack t;
  t.path = path;
  t.label = std::filesystem::path(path).filename().string();
  t.rows = eval::read_track_csv(path);
  if (t.rows.empty()) throw InputError(path, 0, "no footfalls to plot");
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto& r = t.rows[i];
    if (std::fabs(r.x) > kMaxPlotCoordinate_m || std::fabs(r.y) > kMaxPlotCoordinate_m ||
        std::fabs(r.t) > kMaxPlotTime_s)
      throw InputError(path, 0, "row " + std::to_string(i + 1) + ": position or time too far out to plot");
  }
  t.loop = eval::score_loop(t.rows);
  return t;
}

// The scorers say what is wrong but not where: the file they were given.
template <typename F>
auto scored(const std::string& file, F&& score) {
  try {
    return score();
  } catch (const std::invalid_argument& e) {
    throw InputError(file, 0, e.what());
  }
}

// p -> R(angle) * M * p, M = diag(1, -1) if mirrored: the GCP scoring's alignment.
PlanPoint align(PlanPoint p, double angle_deg, bool mirrored) {
  const double a = angle_deg * std::numbers::pi / 180.0;
  const double y = mirrored ? -p.y : p.y;
  return {std::cos(a) * p.x - std::sin(a) * y, std::sin(a) * p.x + std::cos(a) * y};
}
PlanPoint unalign(PlanPoint p, double angle_deg, bool mirrored) {
  const double a = -angle_deg * std::numbers::pi / 180.0;
  const PlanPoint r{std::cos(a) * p.x - std::sin(a) * p.y, std::sin(a) * p.x + std::cos(a) * p.y};
  return {r.x, mirrored ? -r.y : r.y};
}

// The track's position at stride 0, which the scoring subtracted from both sides: a matched
// stride's footfall minus its relative position. (No matched stride: the first footfall.)
PlanPoint stride0_offset(const PlotTrack& t) {
  for (const auto& s : t.gcp->per_stride)
    if (s.footfall >= 0) {
      const auto& r = t.rows[static_cast<std::size_t>(s.footfall)];
      return {r.x - s.track_x, r.y - s.track_y};
    }
  return {t.rows.front().x, t.rows.front().y};
}

void load_gcp(const PlotRequest& request, PlotInput& in) {
  const auto truth =
      eval::read_gcp_ground_truth(request.gcp, eval::resolve_stride_times_path(request.gcp, request.stride_times));
  for (auto& t : in.tracks) t.gcp = scored(request.gcp, [&] { return eval::score_gcp(t.rows, truth); });
  const PlotTrack& first = in.tracks.front();
  const PlanPoint o1 = stride0_offset(first);
  for (std::size_t k = 0; k < in.tracks.size(); ++k) {
    PlotTrack& t = in.tracks[k];
    const PlanPoint ok = stride0_offset(t);
    for (const auto& r : t.rows) {
      PlanPoint p{r.x - ok.x, r.y - ok.y};
      if (k > 0) {
        p = align(unalign(p, t.gcp->rotation_deg, t.gcp->mirrored), first.gcp->rotation_deg, first.gcp->mirrored);
      }
      t.plan.push_back({o1.x + p.x, o1.y + p.y});
    }
  }
  double distance = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (i > 0) distance += std::hypot(truth[i].x - truth[i - 1].x, truth[i].y - truth[i - 1].y);
    const auto& s = first.gcp->per_stride[i];
    in.gcps.push_back({s.stride, {o1.x + s.truth_x, o1.y + s.truth_y}, distance});
  }
}

void load_truth(const PlotRequest& request, PlotInput& in) {
  const auto files = eval::sim_truth_files(request.truth_dir);
  eval::TruthOptions options;
  options.align_min_distance_m = request.align_m;
  for (auto& t : in.tracks) {
    t.truth = scored(request.truth_dir, [&] { return eval::score_truth(t.rows, request.truth_dir, options); });
    for (const auto& f : t.truth->per_footfall) t.plan.push_back({f.track_x, f.track_y});
  }
  eval::TruthReader reader(files.truth);
  eval::TruthSample s;
  PlanPoint last;
  while (reader.next(s)) {
    last = {s.x, s.y};
    // Every IMU sample is far more than a figure can show.
    if (in.truth_path.empty() || std::hypot(last.x - in.truth_path.back().x, last.y - in.truth_path.back().y) >= kTruthStep_m)
      in.truth_path.push_back(last);
  }
  // Where the walk ends.
  if (!in.truth_path.empty() && (last.x != in.truth_path.back().x || last.y != in.truth_path.back().y))
    in.truth_path.push_back(last);
  in.seed = eval::read_sim_seed(files.meta);
}

}  // namespace

PlotInput load_plot_input(const PlotRequest& request) {
  if (request.tracks.empty()) throw std::invalid_argument("no track to plot");
  if (!request.gcp.empty() && !request.truth_dir.empty())
    throw std::invalid_argument("GCPs and simulator truth are exclusive");
  PlotInput in;
  for (const auto& path : request.tracks) in.tracks.push_back(read_track(path));
  if (!request.gcp.empty()) {
    in.kind = TruthKind::gcp;
    in.truth_source = request.gcp;
    load_gcp(request, in);
  } else if (!request.truth_dir.empty()) {
    in.kind = TruthKind::simulation;
    in.truth_source = request.truth_dir;
    load_truth(request, in);
  } else {
    for (auto& t : in.tracks)
      for (const auto& r : t.rows) t.plan.push_back({r.x, r.y});
  }
  return in;
}

}  // namespace pdrnav::plot
