#include "pdrnav/aiding/heading_fusion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pdrnav/sdk/angles.hpp"

namespace pdrnav {

namespace {
using angles::wrap_pi;
using angles::wrap_two_pi;
}  // namespace

HeadingFusion::HeadingFusion(std::vector<std::unique_ptr<HeadingAid>> aids, ContextManager contexts)
    : aids_(std::move(aids)), contexts_(std::move(contexts)), outputs_(aids_.size()) {
  // Names without an instance belong to optional instances that failed to load (the loader
  // warned); the config layer has already checked that every name is defined.
  fused_.context = contexts_.current();
  for (const auto& aid : aids_) aid->set_active(false);
  activate_current(0.0, 0.0);
}

HeadingAid* HeadingFusion::find(const std::string& instance) const {
  for (const auto& a : aids_)
    if (a->instance_name() == instance) return a.get();
  return nullptr;
}

void HeadingFusion::activate_current(double fused_heading, double variance) {
  for (const auto& name : contexts_.active_instances()) {
    if (HeadingAid* a = find(name)) {
      a->seed(fused_heading, variance);
      a->set_active(true);
    }
  }
}

const FusedHeading& HeadingFusion::on_footfall(const Footfall& f, std::span<const NavigatedSample> samples) {
  // An absolute fused heading never had the PDR drift that the filter removes while the
  // walker stands (Footfall::rest_heading_correction_rad): keep it out.
  if (fused_.absolute) fused_.correction_rad = wrap_pi(fused_.correction_rad - f.rest_heading_correction_rad);
  // The heading before this footfall's outputs: the PDR heading with the held correction,
  // its variance grown by what the PDR heading accumulated since the correction was set.
  const double fused_before = wrap_two_pi(f.heading_rad + fused_.correction_rad);
  const double variance_before = correction_variance_ + std::max(0.0, f.heading_variance - pdr_variance_at_correction_);

  fused_.switched = contexts_.update(f.t);
  if (fused_.switched) {
    for (const auto& aid : aids_) aid->set_active(false);
    activate_current(fused_before, variance_before);
    fused_.context = contexts_.current();
  }

  for (std::size_t i = 0; i < aids_.size(); ++i)
    outputs_[i] = aids_[i]->on_footfall(f, samples, fused_before, variance_before, fused_.absolute);

  bool applied = false;
  for (const auto& name : contexts_.active_instances()) {
    for (std::size_t i = 0; i < aids_.size() && !applied; ++i) {
      if (aids_[i]->instance_name() != name) continue;
      const HeadingOutput& o = outputs_[i];
      if (o.kind == HeadingOutput::Kind::absolute_heading) {
        fused_.correction_rad = wrap_pi(o.heading_rad - f.heading_rad);
        fused_.absolute = true;
      } else if (o.kind == HeadingOutput::Kind::heading_correction) {
        fused_.correction_rad = wrap_pi(o.heading_rad);
      } else {
        continue;
      }
      correction_variance_ = o.variance_rad2;
      pdr_variance_at_correction_ = f.heading_variance;
      fused_.source = name;
      applied = true;
    }
    if (applied) break;
  }
  fused_.heading_rad = wrap_two_pi(f.heading_rad + fused_.correction_rad);
  fused_.variance_rad2 = correction_variance_ + std::max(0.0, f.heading_variance - pdr_variance_at_correction_);
  return fused_;
}

}  // namespace pdrnav
