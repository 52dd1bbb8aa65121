// The LORD ground-truth readers: read_gcp_csv (stride_number,gcp_x_m,gcp_y_m),
// read_stride_times_csv (strideIndex,timestamp,...) and read_gcp_ground_truth pairing the
// two (the input as both files, so a header with all five columns reaches the pairing).
// Oracles: no crash or undocumented exception; what loads is what the header comment
// promises (at least one row, increasing strides/indices/times, finite values).
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fuzz_common.hpp"
#include "pdrnav/eval/ground_truth.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pdrnav_fuzz;
  namespace eval = pdrnav::eval;
  const std::string path = write_file("truth_GCP.csv", data, size);
  expect_documented([&] {
    const auto gcp = eval::read_gcp_csv(path);
    require(!gcp.empty(), "read_gcp_csv: empty result");
    for (std::size_t i = 0; i < gcp.size(); ++i) {
      require(std::isfinite(gcp[i].x) && std::isfinite(gcp[i].y), "read_gcp_csv: non-finite point");
      require(i == 0 || gcp[i].stride > gcp[i - 1].stride, "read_gcp_csv: strides do not increase");
    }
  });
  expect_documented([&] {
    const auto st = eval::read_stride_times_csv(path);
    require(!st.empty(), "read_stride_times_csv: empty result");
    for (std::size_t i = 0; i < st.size(); ++i) {
      require(std::isfinite(st[i].t) && st[i].sample_index >= 0, "read_stride_times_csv: bad row");
      require(i == 0 || (st[i].t > st[i - 1].t && st[i].sample_index > st[i - 1].sample_index),
              "read_stride_times_csv: not increasing");
    }
  });
  expect_documented([&] {
    const auto truth = eval::read_gcp_ground_truth(path, path);
    require(std::isfinite(eval::gcp_path_length(truth)) || truth.empty(), "gcp_path_length not finite");
  });
  return 0;
}
