#pragma once
// Fuses the PDR heading with the heading-aiding instances: every instance sees every
// footfall (inactive ones in shadow mode, e.g. to keep calibrating), but only the output of
// the context's active instances is applied:
//   fused heading = PDR heading + correction,
// with the correction taken from the first active instance that speaks (absolute heading:
// correction = heading - PDR heading; heading correction: as given) and held while none
// does. At a context switch the newly active instances are seeded with the current fused
// heading and its variance, so the track has no jump.
//
// A context classifier (optional) sees every footfall after the aids, with what each said; its
// proposal goes to the ContextManager, which switches at a later footfall if it persists.
//
// An instance that breaks the ABI contract (PluginError: a non-finite heading, a call that
// returns PDRNAV_ERROR, ...) is taken out of the run, like an isolated one that crashed: it
// says nothing from then on, disabled_reason() says why, and the others and the PDR heading
// go on. A locator must not lose its track to one bad aid. A classifier that breaks it is taken
// out the same way, and so is an isolated one whose process crashed or hung
// (classifier_disabled_reason()): the context then changes only on command.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "pdrnav/aiding/context_classifier.hpp"
#include "pdrnav/aiding/context_manager.hpp"
#include "pdrnav/aiding/heading_aid.hpp"

namespace pdrnav {

struct FusedHeading {
  double heading_rad = 0.0;      // compass, clockwise from north, [0, 2pi)
  double correction_rad = 0.0;   // added to the PDR heading, wrapped to (-pi, pi]
  double variance_rad2 = 0.0;
  std::string source = "pdr";    // instance that set the correction ("pdr": none yet)
  std::string context;
  bool switched = false;         // the context changed at this footfall
  bool absolute = false;         // an absolute heading has set it (else relative to the start)
};

class HeadingFusion {
 public:
  HeadingFusion(std::vector<std::unique_ptr<HeadingAid>> aids, ContextManager contexts,
                std::unique_ptr<ContextClassifier> classifier = nullptr);

  ContextManager& contexts() { return contexts_; }
  const ContextManager& contexts() const { return contexts_; }
  const std::vector<std::unique_ptr<HeadingAid>>& aids() const { return aids_; }
  // The outputs of every instance at the last footfall, in the order of aids().
  const std::vector<HeadingOutput>& last_outputs() const { return outputs_; }

  const FusedHeading& on_footfall(const Footfall& f, std::span<const NavigatedSample> samples);
  const FusedHeading& current() const { return fused_; }
  // Why aid i was taken out of the run ("" while it is in): its own reason (an isolated
  // instance that crashed or hung) or the contract it broke here.
  std::string disabled_reason(std::size_t i) const;

  const ContextClassifier* classifier() const { return classifier_.get(); }
  // The classifier's proposal at the last footfall (status "disabled: why" once it broke).
  const ContextProposal& last_proposal() const { return proposal_; }
  // Why the classifier was taken out of the run ("" while it is in): the contract it broke
  // here, or its own reason (an isolated one that crashed or hung).
  std::string classifier_disabled_reason() const;

 private:
  void activate_current(double fused_heading, double variance);
  // reports_ over every aid's output slot, with the current context's active flags.
  void point_reports();
  // Runs one call into aid i; a PluginError disables the aid instead of ending the run.
  template <class Call>
  void guarded(std::size_t i, double t, Call&& call);

  void classify(const Footfall& f, std::span<const NavigatedSample> samples, double fused_heading, double variance);

  std::vector<std::unique_ptr<HeadingAid>> aids_;
  ContextManager contexts_;
  std::unique_ptr<ContextClassifier> classifier_;
  ContextProposal proposal_;
  std::string classifier_broke_;
  std::vector<AidReport> reports_;
  std::vector<HeadingOutput> outputs_;
  std::vector<std::string> broke_;           // per aid: the contract it broke, "" if none
  FusedHeading fused_;
  double last_t_ = 0.0;                      // time of the last footfall (for messages)
  double correction_variance_ = 0.0;         // heading variance when the correction was set
  double pdr_variance_at_correction_ = 0.0;  // the PDR heading variance at that moment
};

}  // namespace pdrnav
