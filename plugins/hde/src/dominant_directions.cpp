#include "pdrnav/hde/dominant_directions.hpp"

#include <cmath>
#include <complex>

#include "pdrnav/sdk/angles.hpp"

namespace pdrnav::hde {
namespace {
using angles::kTwoPi;
using angles::wrap_pi;
using angles::wrap_two_pi;
}  // namespace

const char* to_string(GridSource s) {
  switch (s) {
    case GridSource::none: return "none";
    case GridSource::configured: return "configured";
    case GridSource::learned: return "learned";
    case GridSource::first_leg: return "one long leg";
  }
  return "?";
}

DominantDirections::DominantDirections(const DominantDirectionsParams& p) : p_(p) {}

void DominantDirections::set_reference(double heading, GridSource source, bool absolute_frame) {
  reference_ = std::fmod(wrap_two_pi(heading), p_.spacing_rad);
  source_ = source;
  absolute_ = absolute_frame;
  candidates_.clear();
}

void DominantDirections::forget() {
  source_ = GridSource::none;
  reference_ = 0.0;
  candidates_.clear();
}

DominantDirections::Nearest DominantDirections::nearest(double heading) const {
  const double k = std::round(wrap_pi(heading - reference_) / p_.spacing_rad);
  Nearest n;
  n.direction_rad = wrap_two_pi(reference_ + k * p_.spacing_rad);
  n.offset_rad = wrap_pi(heading - n.direction_rad);
  return n;
}

void DominantDirections::withdraw(std::uint64_t id) {
  std::erase_if(candidates_, [id](const Candidate& c) { return c.id == id; });
}

bool DominantDirections::offer_leg(std::uint64_t id, double direction, double variance, bool absolute_frame) {
  if (known() || !std::isfinite(direction) || !(variance > 0.0)) return false;
  if (absolute_frame != candidates_absolute_) {
    candidates_.clear();  // legs walked in another frame cannot be compared
    candidates_absolute_ = absolute_frame;
  }
  const Candidate c{id, direction, 1.0 / variance};
  if (!candidates_.empty() && candidates_.back().id == id)
    candidates_.back() = c;
  else
    candidates_.push_back(c);
  if (candidates_.size() > p_.max_candidates) candidates_.erase(candidates_.begin());

  // Directions modulo the spacing become angles on a full circle (times 2pi/spacing), where a
  // circular mean is well defined.
  const double scale = kTwoPi / p_.spacing_rad;
  std::size_t best_n = 0;
  double best_w = 0.0, best_ref = 0.0;
  for (const Candidate& seed : candidates_) {
    std::complex<double> sum(0.0, 0.0);
    double w = 0.0;
    std::size_t n = 0;
    for (const Candidate& o : candidates_) {
      if (std::abs(wrap_pi(scale * (o.direction_rad - seed.direction_rad))) / scale > 2.0 * p_.agreement_rad) continue;
      sum += o.weight * std::polar(1.0, scale * o.direction_rad);
      w += o.weight;
      ++n;
    }
    const double ref = std::arg(sum) / scale;
    // Every member must lie within the agreement of the cluster's mean, and (with more than
    // one leg) two of them must point different ways: legs along one direction agree modulo
    // any spacing, so they say nothing about a grid (a tunnel, or a straight split in two).
    bool ok = true, different = p_.learn_legs < 2;
    for (const Candidate& o : candidates_) {
      const double off = std::abs(wrap_pi(scale * (o.direction_rad - seed.direction_rad))) / scale;
      if (off > 2.0 * p_.agreement_rad) continue;
      if (std::abs(wrap_pi(scale * (o.direction_rad - ref))) / scale > p_.agreement_rad) ok = false;
      if (std::abs(wrap_pi(o.direction_rad - seed.direction_rad)) > 2.0 * p_.agreement_rad) different = true;
    }
    ok = ok && different;
    if (ok && (n > best_n || (n == best_n && w > best_w))) {
      best_n = n;
      best_w = w;
      best_ref = ref;
    }
  }
  if (best_n < p_.learn_legs) return false;
  set_reference(best_ref, GridSource::learned, absolute_frame);
  return true;
}

}  // namespace pdrnav::hde
