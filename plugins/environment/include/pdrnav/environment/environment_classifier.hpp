#pragma once
// The built-in context classifier's rules (docs/contexts.md): outdoor, indoor or tunnel from
// what the magnetometer module measures and how the walker's path bends. No ABI here: the
// plugin (src/environment_plugin.cpp) feeds it one StrideEvidence per footfall.
//
//  - The magnetic evidence of a stride is the field strength and dip against the site's
//    IGRF-14 reference, as the magnetometer module reports them (field_error_pct,
//    dip_error_deg). Outdoors, away from steel, both stay near zero (a clean trail: |field
//    error| p90 0.3 %, |dip error| p90 0.3 deg); steel in buildings and rails in tunnels move
//    them by several percent and degrees. The thresholds are the magnetometer module's own
//    disturbance thresholds (4 %, 2 deg), so "clean" means what the heading module trusts.
//  - Clean on almost every stride of a long window, or leaving a disturbed place on a run of
//    clean strides longer than any such place shows: outdoor. Disturbed on most strides of a
//    short window: indoor or tunnel, told apart by the path: a tunnel is one long straight
//    path (no more than max_path_turn_deg of heading change over straight_path_m; a 300 m
//    radius bend turns 9.5 deg in 50 m), a building has corners; and indoors, a straight that
//    a grid-mode HDE is snapping to the building's grid is a corridor (hospitals have 180-m
//    ones).
//  - Without a reference (no magnetometer, no site, not calibrated yet) nothing can be said
//    from the field: after a window of such strides the proposal is `unknown`, and the
//    deployment decides what `unknown` activates.
#include <cstddef>
#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pdrnav::environment {

struct ClassifierParameters {
  double clean_field_pct = 4.0;        // |field error| at or below: clean (the mag module's threshold)
  double clean_dip_deg = 2.0;          // |dip error| at or below: clean
  std::size_t clean_strides = 20;      // window for "outdoor" (about 28 m; out of "unknown": disturbed_strides)
  double clean_fraction = 0.9;         // of it clean: outdoor (a manhole cover spoils 2-3 strides)
  // Clean strides in a row that end a disturbed context sooner than that window: no more than
  // 2 come in a row inside the simulated buildings' steel and rebar, 7 along a tunnel's
  // rails; 12 (about 16 m) is over both with room, and with the hysteresis fits in the 20 s
  // after a change that scoring leaves out.
  std::size_t exit_clean_run = 12;
  std::size_t disturbed_strides = 10;  // window for "indoor"/"tunnel" (about 14 m)
  double disturbed_fraction = 0.5;     // of it disturbed
  double straight_path_m = 50.0;       // a tunnel: this much path without a turn...
  double straight_path_indoor_m = 100.0;  // ...or this much when indoors already (long corridors)
  double max_path_turn_deg = 20.0;     // ...of more than this
  double min_stride_m = 0.2;           // shorter strides (standing, shuffling) carry no direction
  std::size_t unknown_strides = 10;    // strides without magnetic evidence before "unknown"
};

// What the classifier learns from one footfall.
struct StrideEvidence {
  double step_east_m = 0.0;   // the stride's displacement (the PDR's frame), without what the
  double step_north_m = 0.0;  //   PDR corrected of its past at a stop
  // What the PDR corrected of its heading at a stop (clockwise, rad): it turns the frame of the
  // later steps, not the walker, so it is taken out of the path's directions.
  double rest_heading_correction_rad = 0.0;
  // The field against the site's reference; nullopt when there is no reference.
  std::optional<double> field_error_pct;
  std::optional<double> dip_error_deg;
  std::string current_context;  // the host's
  // An active grid-mode HDE is snapping this stride's leg to the building's dominant
  // directions: a long straight here is one of the building's corridors, not a tunnel.
  bool on_building_grid = false;
};

struct Proposal {
  std::string context;  // "" : no opinion
  double confidence = 0.0;
  std::string reason;
  std::vector<std::pair<std::string, double>> values;
};

class EnvironmentClassifier {
 public:
  explicit EnvironmentClassifier(ClassifierParameters p = {});
  Proposal update(const StrideEvidence& e);
  const ClassifierParameters& parameters() const { return p_; }

 private:
  enum class Field { none, clean, disturbed };
  // Fraction of the last n strides with magnetic evidence that are `which` (nullopt: fewer
  // than n strides had evidence).
  std::optional<double> fraction(Field which, std::size_t n) const;
  // Spread (max - min) of the walked direction over the last `length_m` of path; `full`
  // when there is that much path.
  struct Spread {
    double rad = 0.0;
    bool full = false;
  };
  Spread path_spread(double length_m) const;

  ClassifierParameters p_;
  std::deque<Field> field_;                       // newest last
  std::size_t without_reference_ = 0;             // strides in a row without evidence
  std::size_t clean_run_ = 0;                     // clean strides in a row (those without evidence skipped)
  struct PathPoint {
    double distance_m;
    double direction_rad;  // unwrapped
  };
  std::deque<PathPoint> path_;
  double distance_m_ = 0.0;
  double rest_correction_rad_ = 0.0;  // sum of the rest corrections so far
};

}  // namespace pdrnav::environment
