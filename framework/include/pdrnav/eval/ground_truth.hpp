#pragma once
// Ground truth for scoring tracks: floor-grid ground-control points (GCP) of every footprint
// and the time of each stride, as published with the LORD 3DM-GX5-25 walks
// (tests/data/lord-3dm-gx5-25/). The GCP frame is a 2-D floor grid, not the navigation frame:
// scoring aligns the two (see scoring.hpp).
#include <string>
#include <vector>

namespace pdrnav::eval {

// One row of SensorConnectData_NN_GCP.csv: stride_number,gcp_x_m,gcp_y_m.
struct GcpPoint {
  long long stride = 0;
  double x = 0.0;  // m, floor grid
  double y = 0.0;
};

// One row of SensorConnectData_NN_strideIndex_timestamp_gcpX_gcpY.csv: strideIndex,timestamp.
// Its gcpX/gcpY columns are a rotated/mirrored copy of the GCPs and are ignored.
struct StrideTime {
  long long sample_index = 0;  // 0-based IMU sample at the end of the stance
  double t = 0.0;              // s, the IMU log's time column
};

// A GCP with its time: row i of both files.
struct GcpStride {
  long long stride = 0;
  double t = 0.0;
  double x = 0.0;
  double y = 0.0;
};

// Strict readers (InputError "FILE:LINE: what"); stride numbers, sample indices and times must
// increase and each file must have at least one row.
std::vector<GcpPoint> read_gcp_csv(const std::string& path);
std::vector<StrideTime> read_stride_times_csv(const std::string& path);

// Both files, paired row by row; different row counts throw InputError.
std::vector<GcpStride> read_gcp_ground_truth(const std::string& gcp_path,
                                             const std::string& stride_times_path);

// The stride-times file that belongs to a GCP file: `explicit_path` if not empty, otherwise
// the GCP name with "_GCP.csv" replaced by "_strideIndex_timestamp_gcpX_gcpY.csv" if that file
// exists. Throws std::runtime_error saying what to pass when neither works.
std::string resolve_stride_times_path(const std::string& gcp_path,
                                      const std::string& explicit_path = {});

// Length of the GCP polyline (start to last stride), i.e. the distance walked, m.
double gcp_path_length(const std::vector<GcpStride>& truth);

}  // namespace pdrnav::eval
