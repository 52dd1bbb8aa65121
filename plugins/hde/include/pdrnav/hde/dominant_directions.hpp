#pragma once
// The building's dominant directions (Borenstein & Ojeda 2010: most straight walking indoors
// runs parallel to a few directions, every 90 deg and sometimes every 45 deg from the
// building's orientation). The reference is, in order of priority:
//  1. configured (params.building_heading_deg, a compass heading), usable only while the
//     fused heading is absolute: in a frame relative to the start it means nothing;
//  2. learned online from the first straight legs: once `learn_legs` legs agree modulo the
//     spacing, their circular mean modulo the spacing (each weighted by the inverse of its
//     direction variance, which includes the fused heading's own uncertainty then, so the
//     early legs of a relative frame count most). The learned grid belongs to the frame it
//     was learned in (absolute or relative to the start);
//  3. one long leg (HdeParams::first_leg_m), only while the fused heading is absolute: the
//     corridor walked from the door, its direction fitted at its start.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pdrnav::hde {

enum class GridSource { none, configured, learned, first_leg };
const char* to_string(GridSource s);

struct DominantDirectionsParams {
  double spacing_rad = 0.0;     // pi/2 or pi/4
  double agreement_rad = 0.0;   // how far a leg may be from the learned grid and still count
  std::size_t learn_legs = 2;   // legs that must agree before a grid is learned
  std::size_t max_candidates = 8;  // the most recent straight legs kept for learning
};

class DominantDirections {
 public:
  explicit DominantDirections(const DominantDirectionsParams& p);

  void set_reference(double heading_rad, GridSource source, bool absolute_frame);
  void forget();  // back to no reference; candidates cleared
  bool known() const { return source_ != GridSource::none; }
  GridSource source() const { return source_; }
  bool absolute_frame() const { return absolute_; }
  double reference_rad() const { return reference_; }  // [0, spacing)
  double spacing_rad() const { return p_.spacing_rad; }

  struct Nearest {
    double direction_rad = 0.0;  // the nearest dominant direction, [0, 2pi)
    double offset_rad = 0.0;     // heading - direction, in [-spacing/2, spacing/2]
  };
  Nearest nearest(double heading_rad) const;

  // A straight leg for learning: its direction in the fused frame and that direction's
  // variance. leg_id names a leg that is still growing (offered again, it replaces itself).
  // Returns true when this offer made the grid known.
  bool offer_leg(std::uint64_t leg_id, double direction_rad, double variance_rad2, bool absolute_frame);
  // A leg offered before turned out to be a curve: it does not count.
  void withdraw(std::uint64_t leg_id);
  std::size_t candidates() const { return candidates_.size(); }

 private:
  struct Candidate {
    std::uint64_t id;
    double direction_rad;
    double weight;
  };
  DominantDirectionsParams p_;
  GridSource source_ = GridSource::none;
  bool absolute_ = false;
  double reference_ = 0.0;
  bool candidates_absolute_ = false;
  std::vector<Candidate> candidates_;
};

}  // namespace pdrnav::hde
