#pragma once
// The host-side view of a context classifier (a loaded plugin's instance, ABI 1.3): at every
// footfall, after the heading aids, it proposes the environment context the walker is in.
// The ContextManager decides what to do with the proposal (hysteresis, dwell, an operator's
// override); a classifier never switches anything itself.
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "pdrnav/aiding/heading_aid.hpp"
#include "pdrnav/core/footfall.hpp"
#include "pdrnav/core/navigated_sample.hpp"

namespace pdrnav {

struct ContextProposal {
  std::string context;      // empty: no opinion
  double confidence = 0.0;  // [0, 1]
  std::string status;       // why, for people
  std::vector<std::pair<std::string, double>> values;
};

// What the classifier is told besides the footfall, its samples and the aids' reports.
struct ClassifierContext {
  std::string current;       // the host's context at this footfall
  bool automatic = true;     // false while an operator's command overrides the classifier
  double fused_heading_rad = 0.0;
  double fused_variance_rad2 = 0.0;
  bool fused_absolute = false;
};

class ContextClassifier {
 public:
  virtual ~ContextClassifier() = default;
  virtual const std::string& instance_name() const = 0;
  virtual const std::string& type() const = 0;
  virtual ContextProposal classify(const Footfall& footfall, std::span<const NavigatedSample> samples,
                                   std::span<const AidReport> reports, const ClassifierContext& context) = 0;
  // Why the classifier took itself out of the run ("" while it is in): an isolated one whose
  // process crashed, exited or hung. It then proposes nothing (status "disabled: ...").
  virtual std::string disabled_reason() const { return {}; }
};

}  // namespace pdrnav
