#include "pdrnav/aiding/heading_fusion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "pdrnav/aiding/plugin_error.hpp"
#include "pdrnav/sdk/angles.hpp"

namespace pdrnav {

namespace {
using angles::wrap_pi;
using angles::wrap_two_pi;
}  // namespace

HeadingFusion::HeadingFusion(std::vector<std::unique_ptr<HeadingAid>> aids, ContextManager contexts,
                             std::unique_ptr<ContextClassifier> classifier)
    : aids_(std::move(aids)),
      contexts_(std::move(contexts)),
      classifier_(std::move(classifier)),
      outputs_(aids_.size()),
      broke_(aids_.size()) {
  // Names without an instance belong to optional instances that failed to load (the loader
  // warned); the config layer has already checked that every name is defined.
  fused_.context = contexts_.current();
  for (std::size_t i = 0; i < aids_.size(); ++i) guarded(i, 0.0, [&] { aids_[i]->set_active(false); });
  activate_current(0.0, 0.0);
}

template <class Call>
void HeadingFusion::guarded(std::size_t i, double t, Call&& call) {
  if (!broke_[i].empty()) return;
  try {
    call();
  } catch (const PluginError& e) {
    char at[64];
    std::snprintf(at, sizeof at, " (at t = %.3f s)", t);
    broke_[i] = e.message() + at;  // the instance is named by whoever reports it
    outputs_[i] = HeadingOutput{};
    outputs_[i].status = "disabled: " + broke_[i];
  }
}

std::string HeadingFusion::disabled_reason(std::size_t i) const {
  return !broke_[i].empty() ? broke_[i] : aids_[i]->disabled_reason();
}

std::string HeadingFusion::classifier_disabled_reason() const {
  if (!classifier_broke_.empty() || !classifier_) return classifier_broke_;
  return classifier_->disabled_reason();
}

void HeadingFusion::classify(const Footfall& f, std::span<const NavigatedSample> samples, double fused_heading,
                             double variance) {
  if (!classifier_ || !classifier_broke_.empty()) return;
  try {
    proposal_ = classifier_->classify(f, samples, reports_,
                                      {contexts_.current(), contexts_.automatic(), fused_heading, variance, fused_.absolute});
  } catch (const PluginError& e) {
    char at[64];
    std::snprintf(at, sizeof at, " (at t = %.3f s)", f.t);
    classifier_broke_ = e.message() + at;
    proposal_ = ContextProposal{};
    proposal_.status = "disabled: " + classifier_broke_;
  }
  contexts_.set_proposal(proposal_.context, proposal_.confidence);
}

void HeadingFusion::point_reports() {
  const auto& active = contexts_.active_instances();
  reports_.resize(aids_.size());
  for (std::size_t i = 0; i < aids_.size(); ++i)
    reports_[i] = {&aids_[i]->instance_name(), &aids_[i]->type(),
                   std::find(active.begin(), active.end(), aids_[i]->instance_name()) != active.end(), &outputs_[i]};
}

void HeadingFusion::activate_current(double fused_heading, double variance) {
  for (const auto& name : contexts_.active_instances()) {
    for (std::size_t i = 0; i < aids_.size(); ++i) {
      if (aids_[i]->instance_name() != name) continue;
      guarded(i, last_t_, [&] {
        aids_[i]->seed(fused_heading, variance);
        aids_[i]->set_active(true);
      });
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

  last_t_ = f.t;
  fused_.switched = contexts_.update(f.t);
  if (fused_.switched) {
    for (std::size_t i = 0; i < aids_.size(); ++i) guarded(i, f.t, [&] { aids_[i]->set_active(false); });
    activate_current(fused_before, variance_before);
    fused_.context = contexts_.current();
  }

  // A disabled aid keeps the output it was disabled with: none, "disabled: why". Each aid
  // hears what the aids configured before it said at this footfall (aid_output, ABI 1.5).
  point_reports();
  for (std::size_t i = 0; i < aids_.size(); ++i)
    guarded(i, f.t, [&] {
      outputs_[i] = aids_[i]->on_footfall(f, samples, fused_before, variance_before, fused_.absolute,
                                          std::span<const AidReport>(reports_.data(), i));
    });

  classify(f, samples, fused_before, variance_before);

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
