#pragma once
// Per-stride figures of a track against its truth, both in the same (aligned) frame, for
// faults that a position error hides until it is large: strides that come out short (the
// median ratio of the track's stride length to the truth's, and the scale of a similarity
// fit of the whole track) and heading that bends (the direction error of each stride).
// Shared by the GCP and the simulator-truth scoring.
#include <cstddef>
#include <string>
#include <vector>

namespace pdrnav::eval {

// One point of the track and the truth at the same instant.
struct StridePoint {
  double t = 0.0;
  double track_x = 0.0, track_y = 0.0;
  double truth_x = 0.0, truth_y = 0.0;
  double path_m = 0.0;  // truth distance walked up to t
  bool valid = true;    // false: not a footfall of the track (a missed stride); strides next to it are not scored
};

// From one point to the next.
struct StrideRow {
  double t = 0.0;                 // the stride's end
  double distance_m = 0.0;        // truth distance walked up to t
  double error_m = 0.0;           // horizontal position error at t
  double stride_m = 0.0;          // track's horizontal step
  double truth_stride_m = 0.0;
  double heading_error_deg = 0.0; // track step direction - truth's in compass degrees (clockwise-positive), (-180, 180]; NaN if the truth step is too short to have one
};

struct StrideMetrics {
  std::size_t strides = 0;        // rows scored
  std::size_t ratio_strides = 0;  // long enough for the length ratio and the heading
  double stride_ratio_median = 0.0;  // median track / truth stride length (NaN if none)
  double similarity_scale = 0.0;     // track size / truth size of the best similarity fit (NaN if degenerate)
  double heading_mean_deg = 0.0;     // of the per-stride direction error
  double heading_rms_deg = 0.0;
  double heading_max_deg = 0.0;      // largest |error|
  std::vector<StrideRow> rows;
};

// Strides shorter than this in the truth have no direction worth scoring, m.
inline constexpr double kMinScoredStrideM = 0.3;

StrideMetrics stride_metrics(const std::vector<StridePoint>& points);

// CSV, one row per stride: t,distance_m,error_m,stride_m,truth_stride_m,heading_error_deg.
// Throws InputError naming the file if it cannot be written.
void write_stride_csv(const std::string& path, const StrideMetrics& m);

}  // namespace pdrnav::eval
