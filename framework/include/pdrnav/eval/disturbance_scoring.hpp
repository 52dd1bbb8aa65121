#pragma once
// Scores a heading aid's disturbance flags (PDRNAV_FLAG_DISTURBED in the aid log of
// `pdrnav run --aid-log`) against the simulator's anomaly truth (footfalls.csv columns
// anomaly_uT and anomaly_heading_deg). Each footfall of an instance falls in one class:
//   inside    the anomaly bends the heading by >= inside_heading_deg or changes the field by
//             >= inside_field_uT: a reading there would mislead the heading filter;
//   outside   < outside_heading_deg and < outside_field_uT: clean;
//   grey      between the two (reported, not judged);
//   calibrating  the aid had no calibration yet (PDRNAV_FLAG_CALIBRATING): it cannot judge.
// The detector is good when it flags nearly all inside footfalls and few outside ones.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pdrnav/eval/sim_truth.hpp"

namespace pdrnav::eval {

struct AidLogRow {
  double t = 0.0;
  long long footfall = 0;
  std::string instance;
  bool active = false;
  std::uint32_t flags = 0;
};

// Strict like the other readers (InputError FILE:LINE); no rows gives an empty vector.
std::vector<AidLogRow> read_aid_log_csv(const std::string& path);

struct DisturbanceClasses {
  double inside_heading_deg = 3.0;
  double inside_field_uT = 5.0;
  double outside_heading_deg = 1.0;
  double outside_field_uT = 1.0;
  double match_tolerance_s = 0.25;  // aid-log row to truth stance end
};

struct FlagCount {
  std::size_t footfalls = 0;
  std::size_t flagged = 0;
  double flagged_pct() const;  // NaN without footfalls
};

struct DisturbanceScore {
  std::string instance;
  FlagCount inside, outside, grey, calibrating;
  std::size_t unmatched = 0;  // rows without a truth stance within the tolerance
};

// One score per instance, in order of first appearance. std::invalid_argument if the truth
// has no anomaly columns.
std::vector<DisturbanceScore> score_disturbance_flags(const std::vector<AidLogRow>& log,
                                                      const std::vector<SimFootfall>& truth,
                                                      const DisturbanceClasses& classes = {});

}  // namespace pdrnav::eval
