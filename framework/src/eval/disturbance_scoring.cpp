#include "pdrnav/eval/disturbance_scoring.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "csv_table.hpp"
#include "pdrnav/sdk/plugin_abi.h"

namespace pdrnav::eval {

std::vector<AidLogRow> read_aid_log_csv(const std::string& path) {
  detail::CsvTable csv(path);
  const std::size_t t = csv.column("t"), ff = csv.column("footfall"), inst = csv.column("instance"),
                    active = csv.column("active"), flags = csv.column("flags");
  std::vector<AidLogRow> rows;
  while (csv.next_row()) {
    AidLogRow r;
    r.t = csv.number(t);
    r.footfall = csv.integer(ff);
    r.instance = csv.text(inst);
    r.active = csv.integer(active) != 0;
    const long long f = csv.integer(flags);
    if (f < 0 || f > 0xFFFFFFFFll) csv.fail("flags must be a 32-bit unsigned number");
    r.flags = static_cast<std::uint32_t>(f);
    if (!rows.empty() && r.t < rows.back().t) csv.fail("t goes backwards");
    rows.push_back(std::move(r));
  }
  return rows;
}

double FlagCount::flagged_pct() const {
  return footfalls ? 100.0 * static_cast<double>(flagged) / static_cast<double>(footfalls)
                   : std::numeric_limits<double>::quiet_NaN();
}

std::vector<DisturbanceScore> score_disturbance_flags(const std::vector<AidLogRow>& log,
                                                      const std::vector<SimFootfall>& truth,
                                                      const DisturbanceClasses& c) {
  if (!truth.empty() && std::isnan(truth.front().anomaly_uT))
    throw std::invalid_argument("the truth footfalls have no anomaly_uT/anomaly_heading_deg columns (an older simulation)");
  std::vector<DisturbanceScore> scores;
  for (const AidLogRow& r : log) {
    auto it = std::find_if(scores.begin(), scores.end(), [&](const DisturbanceScore& s) { return s.instance == r.instance; });
    if (it == scores.end()) {
      scores.push_back({});
      scores.back().instance = r.instance;
      it = scores.end() - 1;
    }
    // Nearest stance end in time (both files are in time order).
    const auto after = std::lower_bound(truth.begin(), truth.end(), r.t,
                                        [](const SimFootfall& f, double t) { return f.t < t; });
    const SimFootfall* best = nullptr;
    for (auto cand : {after, after == truth.begin() ? truth.end() : after - 1}) {
      if (cand == truth.end()) continue;
      if (!best || std::abs(cand->t - r.t) < std::abs(best->t - r.t)) best = &*cand;
    }
    if (!best || std::abs(best->t - r.t) > c.match_tolerance_s) {
      ++it->unmatched;
      continue;
    }
    FlagCount* cls = &it->grey;
    if (r.flags & PDRNAV_FLAG_CALIBRATING) {
      cls = &it->calibrating;
    } else if (best->anomaly_heading_deg >= c.inside_heading_deg || best->anomaly_uT >= c.inside_field_uT) {
      cls = &it->inside;
    } else if (best->anomaly_heading_deg < c.outside_heading_deg && best->anomaly_uT < c.outside_field_uT) {
      cls = &it->outside;
    }
    ++cls->footfalls;
    cls->flagged += (r.flags & PDRNAV_FLAG_DISTURBED) ? 1 : 0;
  }
  return scores;
}

}  // namespace pdrnav::eval
