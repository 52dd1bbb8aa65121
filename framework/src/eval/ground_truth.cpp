#include "pdrnav/eval/ground_truth.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "csv_table.hpp"
#include "pdrnav/common/error.hpp"

namespace pdrnav::eval {

std::vector<GcpPoint> read_gcp_csv(const std::string& path) {
  detail::CsvTable csv(path);
  const auto cs = csv.column("stride_number");
  const auto cx = csv.column("gcp_x_m");
  const auto cy = csv.column("gcp_y_m");
  std::vector<GcpPoint> gcp;
  while (csv.next_row()) {
    GcpPoint p;
    p.stride = csv.integer(cs);
    p.x = csv.coordinate(cx);
    p.y = csv.coordinate(cy);
    if (!gcp.empty() && p.stride <= gcp.back().stride) {
      csv.fail("column 'stride_number': stride number does not increase");
    }
    gcp.push_back(p);
  }
  if (gcp.empty()) throw InputError(path, 0, "no ground-control points");
  return gcp;
}

std::vector<StrideTime> read_stride_times_csv(const std::string& path) {
  detail::CsvTable csv(path);
  const auto ci = csv.column("strideIndex");
  const auto ct = csv.column("timestamp");
  std::vector<StrideTime> strides;
  while (csv.next_row()) {
    StrideTime s;
    s.sample_index = csv.integer(ci);
    s.t = csv.number(ct);
    if (s.sample_index < 0) csv.fail("column 'strideIndex': negative sample index");
    if (!strides.empty() && s.sample_index <= strides.back().sample_index) {
      csv.fail("column 'strideIndex': sample index does not increase");
    }
    if (!strides.empty() && !(s.t > strides.back().t)) {
      csv.fail("column 'timestamp': time does not increase");
    }
    strides.push_back(s);
  }
  if (strides.empty()) throw InputError(path, 0, "no strides");
  return strides;
}

std::vector<GcpStride> read_gcp_ground_truth(const std::string& gcp_path,
                                             const std::string& stride_times_path) {
  const auto gcp = read_gcp_csv(gcp_path);
  const auto times = read_stride_times_csv(stride_times_path);
  if (gcp.size() != times.size()) {
    throw InputError(stride_times_path, 0,
                     std::to_string(times.size()) + " strides, but " + gcp_path + " has " +
                         std::to_string(gcp.size()));
  }
  std::vector<GcpStride> truth(gcp.size());
  for (std::size_t i = 0; i < gcp.size(); ++i) {
    truth[i] = {gcp[i].stride, times[i].t, gcp[i].x, gcp[i].y};
  }
  return truth;
}

std::string resolve_stride_times_path(const std::string& gcp_path,
                                      const std::string& explicit_path) {
  if (!explicit_path.empty()) return explicit_path;
  static constexpr std::string_view kGcpSuffix = "_GCP.csv";
  if (!gcp_path.ends_with(kGcpSuffix)) {
    throw std::runtime_error(gcp_path + ": name does not end in " + std::string(kGcpSuffix) +
                             "; pass the stride times with --stride-times");
  }
  const std::string derived = gcp_path.substr(0, gcp_path.size() - kGcpSuffix.size()) +
                              "_strideIndex_timestamp_gcpX_gcpY.csv";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(derived, ec)) {
    throw std::runtime_error(derived +
                             ": stride-times file not found; pass it with --stride-times");
  }
  return derived;
}

double gcp_path_length(const std::vector<GcpStride>& truth) {
  double length = 0.0;
  for (std::size_t i = 1; i < truth.size(); ++i) {
    length += std::hypot(truth[i].x - truth[i - 1].x, truth[i].y - truth[i - 1].y);
  }
  return length;
}

}  // namespace pdrnav::eval
