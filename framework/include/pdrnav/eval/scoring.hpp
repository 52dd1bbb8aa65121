#pragma once
// Scores a track against ground truth. Horizontal errors only (the GCPs are 2-D).
//
// GCP scoring: each GCP stride is paired with the footfall nearest in time (within
// match_tolerance_s). A stride with no footfall that close is "missed" and is scored against
// the track linearly interpolated at its time (clamped to the first/last footfall), so a
// missed stance still costs its error. Both sides are taken relative to stride 0 (the track at
// stride 0's time, the first GCP). The GCP frame is then aligned to the navigation frame by a
// rotation about the start, and optionally a mirror:
//     p_nav ~= R(rotation) * M * g,   M = diag(1, -1) if mirrored, else identity,
// with the rotation chosen so that the anchor stride (the first GCP at least
// anchor_min_distance_m from the start; the farthest one if none is) points the same way in
// both frames. Both handednesses are tried and the one with the lower mean error is kept.
#include <cstddef>
#include <vector>

#include "pdrnav/eval/ground_truth.hpp"
#include "pdrnav/eval/stride_metrics.hpp"
#include "pdrnav/eval/track_file.hpp"

namespace pdrnav::eval {

struct GcpOptions {
  double match_tolerance_s = 0.25;
  double anchor_min_distance_m = 5.0;
};

struct StrideResult {
  long long stride = 0;
  double t = 0.0;
  bool missed = false;
  long long footfall = -1;        // index into the track, -1 if missed
  double track_x = 0.0;           // track relative to its stride-0 position, navigation frame
  double track_y = 0.0;
  double truth_x = 0.0;           // aligned GCP, navigation frame
  double truth_y = 0.0;
  double error_m = 0.0;           // horizontal distance between the two
};

struct GcpScore {
  std::size_t strides = 0;        // GCP rows, the start (stride 0) included
  std::size_t missed = 0;
  std::vector<long long> missed_strides;
  std::size_t footfalls = 0;      // rows in the track
  double distance_m = 0.0;        // GCP polyline length
  // Over all strides (the start, zero by construction, included).
  double mean_m = 0.0;
  double max_m = 0.0;
  double final_m = 0.0;           // last stride
  double mean_pct = 0.0;          // of distance_m
  double max_pct = 0.0;
  double final_pct = 0.0;
  bool mirrored = false;
  double rotation_deg = 0.0;      // counter-clockwise (about up), GCP frame -> navigation frame
  long long anchor_stride = 0;
  std::vector<StrideResult> per_stride;
  // Stride lengths and directions between consecutive matched strides (stride_metrics.hpp).
  StrideMetrics stride_stats;
};

// Throws std::invalid_argument for an empty track, fewer than two GCP strides, GCPs that never
// leave the start, or times that do not increase.
GcpScore score_gcp(const std::vector<TrackRow>& track, const std::vector<GcpStride>& truth,
                   const GcpOptions& options = {});

// Loop closure: how far the track ends from where it started. The start is the origin, which
// the track format defines as the start point.
struct LoopScore {
  std::size_t footfalls = 0;
  double distance_m = 0.0;        // horizontal path length, origin -> first row -> ... -> last
  double end_to_start_m = 0.0;    // horizontal distance of the last row from the origin
  double end_to_start_pct = 0.0;  // of distance_m; NaN if the track never moved
};

LoopScore score_loop(const std::vector<TrackRow>& track);

}  // namespace pdrnav::eval
