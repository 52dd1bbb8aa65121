// The simulator's ground truth as `pdrnav evaluate --sim` reads it: truth.csv through
// TruthReader and sample_truth (at the first, middle and last time the file has),
// footfalls.csv through read_sim_footfalls_csv, and meta.json's seed (a plain text search).
// Each input is tried as all three. Oracles: no crash or undocumented exception; what loads
// keeps the promises of sim_truth.hpp (increasing times, headings in [0, 360), path length
// not decreasing, anomaly columns in range).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz_common.hpp"
#include "pdrnav/eval/sim_truth.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pdrnav_fuzz;
  namespace eval = pdrnav::eval;
  const std::string path = write_file("truth.csv", data, size);

  std::vector<double> span;
  expect_documented([&] {
    eval::TruthReader reader(path);
    eval::TruthSample s;
    double previous = 0;
    for (std::size_t n = 0; reader.next(s) && n < 100000; ++n) {
      require(std::isfinite(s.t) && (n == 0 || s.t > previous), "TruthReader: time not finite or not increasing");
      require(!s.context.empty(), "TruthReader: empty context");
      if (span.empty()) span.push_back(s.t);
      previous = s.t;
    }
    if (!span.empty()) span.push_back(previous);
  });
  if (span.size() == 2) {
    const std::vector<double> times{span[0], span[0] / 2 + span[1] / 2, span[1]};
    expect_documented([&] {
      const auto poses = eval::sample_truth(path, times);
      require(poses.size() == times.size(), "sample_truth: one pose per time");
      for (std::size_t i = 0; i < poses.size(); ++i) {
        const auto& p = poses[i];
        require(p.heading_deg >= 0 && p.heading_deg < 360, "sample_truth: heading outside [0, 360)");
        require(!std::isnan(p.path_m) && (i == 0 || p.path_m >= poses[i - 1].path_m),
                "sample_truth: path length decreases");
      }
    });
  }

  expect_documented([&] {
    const auto footfalls = eval::read_sim_footfalls_csv(path);
    for (std::size_t i = 0; i < footfalls.size(); ++i) {
      const auto& f = footfalls[i];
      require(i == 0 || (f.index > footfalls[i - 1].index && f.t > footfalls[i - 1].t),
              "read_sim_footfalls_csv: not increasing");
      require(std::isnan(f.anomaly_uT) == std::isnan(f.anomaly_heading_deg), "anomaly columns come together");
      require(std::isnan(f.anomaly_uT) || (f.anomaly_uT >= 0 && f.anomaly_heading_deg >= 0 && f.anomaly_heading_deg <= 180),
              "read_sim_footfalls_csv: anomaly out of range");
    }
  });

  (void)eval::read_sim_seed(path);  // documented not to throw for any content
  return 0;
}
