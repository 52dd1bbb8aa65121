// Context classifiers at the host boundary (ABI 1.3): the built-in "environment" loads as a
// classifier and answers through the ABI from an aid's reported values; a library of the
// other kind is refused either way with a one-line reason; a malformed proposal is a broken
// contract; the fusion switches on a persisting proposal and takes a broken classifier out of
// the run without losing the track. Process isolation: test_classifier_isolation.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "pdrnav/aiding/heading_aid_loader.hpp"
#include "pdrnav/aiding/heading_fusion.hpp"
#include "pdrnav/aiding/plugin_error.hpp"
#include "pdrnav/aiding/plugin_output_validation.hpp"
#include "pdrnav/common/error.hpp"

namespace pdrnav {
namespace {

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << "in: " << (text)

std::unique_ptr<ContextClassifier> load_classifier(const std::string& yaml) {
  const ConfigNode root = ConfigNode::parse(yaml, "mem.yaml");
  std::vector<std::string> warnings;
  return load_context_classifier(root.child("contexts").child("classifier"), root.find_child("aiding"), "", {},
                                 warnings);
}

template <class E>
std::string error_of(const std::string& yaml) {
  try {
    load_classifier(yaml);
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

Footfall stride(std::uint64_t i) {
  Footfall f;
  f.index = i;
  f.t = 1.0 + static_cast<double>(i);
  f.step = Eigen::Vector3d(0.0, 1.4, 0.0);
  return f;
}

TEST(ContextClassifierAbi, TheBuiltInClassifierReadsTheMagnetometersValues) {
  auto c = load_classifier("contexts:\n  classifier:\n    type: environment\n");
  ASSERT_TRUE(c);
  EXPECT_EQ(c->type(), "environment");
  const std::string mag = "mag", type = "magnetometer";
  HeadingOutput clean;
  clean.values = {{"field_error_pct", 0.2}, {"dip_error_deg", -0.1}};
  const AidReport report{&mag, &type, true, &clean};
  ContextProposal p;
  for (std::uint64_t i = 0; i < 10; ++i) p = c->classify(stride(i), {}, {&report, 1}, {"unknown", true, 0, 0, false});
  EXPECT_EQ(p.context, "outdoor");
  EXPECT_DOUBLE_EQ(p.confidence, 1.0);
  EXPECT_HAS(p.status, "field and dip match");
  // Without the magnetometer's values there is nothing to go on.
  HeadingOutput none;
  const AidReport silent{&mag, &type, true, &none};
  for (std::uint64_t i = 10; i < 30; ++i) p = c->classify(stride(i), {}, {&silent, 1}, {"outdoor", true, 0, 0, false});
  EXPECT_EQ(p.context, "unknown");
}

TEST(ContextClassifierAbi, ALibraryOfTheOtherKindIsRefused) {
  EXPECT_HAS(error_of<PluginError>("contexts:\n  classifier:\n    type: fixed-offset\n"),
             "context classifier 'classifier': ");
  EXPECT_HAS(error_of<PluginError>("contexts:\n  classifier:\n    type: fixed-offset\n"),
             "'fixed-offset' is a heading aid, not a context classifier");
  const ConfigNode root = ConfigNode::parse("aiding:\n  instances:\n    env:\n      type: environment\n", "mem.yaml");
  std::vector<std::string> warnings;
  try {
    load_heading_aids(root.child("aiding"), "", {}, warnings);
    ADD_FAILURE() << "a classifier was loaded as a heading aid";
  } catch (const PluginError& e) {
    EXPECT_HAS(std::string(e.what()), "mem.yaml:4: heading aid 'env': ");
    EXPECT_HAS(std::string(e.what()), "is a context classifier, not a heading aid");
  }
}

TEST(ContextClassifierAbi, UnknownParamsAreRejected) {
  EXPECT_HAS(error_of<ConfigError>("contexts:\n  classifier:\n    type: environment\n    params: {clean_strid: 5}\n"),
             "clean_strid");
  EXPECT_HAS(error_of<PluginError>("contexts:\n  classifier:\n    type: environment\n    params: {clean_strides: 0.5}\n"),
             "params.clean_strides: must be a whole number");
  // Optional: a warning, and no classifier.
  const ConfigNode root =
      ConfigNode::parse("contexts:\n  classifier:\n    type: not-installed\n    optional: true\n", "mem.yaml");
  std::vector<std::string> warnings;
  EXPECT_FALSE(load_context_classifier(root.child("contexts").child("classifier"), std::nullopt, "", {}, warnings));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_HAS(warnings[0], "optional instance: going on without it");
}

TEST(ContextClassifierAbi, AMalformedProposalBreaksTheContract) {
  pdrnav_context_proposal p{};
  p.struct_size = sizeof p;
  std::snprintf(p.context, sizeof p.context, "indoor");
  p.confidence = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(validate_context_proposal(p, "at footfall 1"), PluginError);
  p.confidence = 1.5;
  EXPECT_THROW(validate_context_proposal(p, "at footfall 1"), PluginError);
  p.confidence = 0.7;
  p.value_count = PDRNAV_MAX_VALUES + 1;
  EXPECT_THROW(validate_context_proposal(p, "at footfall 1"), PluginError);
  p.value_count = 0;
  // No NUL in the whole array: cut at its end, not read past it.
  std::memset(p.context, 'x', sizeof p.context);
  const ContextProposal ok = validate_context_proposal(p, "at footfall 1");
  EXPECT_EQ(ok.context.size(), sizeof p.context);
  // No opinion needs no confidence.
  p.context[0] = '\0';
  p.confidence = std::numeric_limits<double>::infinity();
  EXPECT_NO_THROW(validate_context_proposal(p, "at footfall 1"));
}

// A classifier that says `context` from t >= after, and breaks at t >= broken_at.
class ScriptedClassifier : public ContextClassifier {
 public:
  ScriptedClassifier(double after, double broken_at) : after_(after), broken_at_(broken_at) {}
  const std::string& instance_name() const override { return name_; }
  const std::string& type() const override { return name_; }
  ContextProposal classify(const Footfall& f, std::span<const NavigatedSample>, std::span<const AidReport> reports,
                           const ClassifierContext& c) override {
    EXPECT_EQ(reports.size(), 1u);
    last_context = c.current;
    if (f.t >= broken_at_) throw PluginError(name_, "classify failed: scripted", "", "context classifier");
    ContextProposal p;
    if (f.t >= after_) {
      p.context = "indoor";
      p.confidence = 0.9;
    }
    return p;
  }
  std::string last_context;

 private:
  std::string name_ = "scripted";
  double after_, broken_at_;
};

class Offset : public HeadingAid {
 public:
  Offset(std::string name, double rad) : name_(std::move(name)), rad_(rad) {}
  const std::string& instance_name() const override { return name_; }
  const std::string& type() const override { return name_; }
  void seed(double, double) override {}
  void set_active(bool) override {}
  HeadingOutput on_footfall(const Footfall&, std::span<const NavigatedSample>, double, double, bool,
                            std::span<const AidReport>) override {
    HeadingOutput o;
    o.kind = HeadingOutput::Kind::heading_correction;
    o.heading_rad = rad_;
    o.variance_rad2 = 1e-4;
    return o;
  }

 private:
  std::string name_;
  double rad_;
};

TEST(ContextClassifierAbi, TheFusionSwitchesOnAPersistingProposalAndSurvivesABrokenClassifier) {
  ContextConfig cc;
  cc.initial = "outdoor";
  cc.active = {{"outdoor", {}}, {"indoor", {"b"}}};
  cc.hysteresis_s = 3.0;
  cc.min_dwell_s = 0.0;
  std::vector<std::unique_ptr<HeadingAid>> aids;
  aids.push_back(std::make_unique<Offset>("b", 0.1));
  auto classifier = std::make_unique<ScriptedClassifier>(10.0, 30.0);
  ScriptedClassifier* sc = classifier.get();
  HeadingFusion fusion(std::move(aids), ContextManager(cc), std::move(classifier));
  double switched_at = -1;
  for (int i = 0; i < 40; ++i) {
    Footfall f;
    f.index = static_cast<std::uint64_t>(i);
    f.t = i;
    const FusedHeading& h = fusion.on_footfall(f, {});
    if (h.switched) switched_at = f.t;
  }
  // Proposed from 10 s on (seen at the next footfall), taken after 3 s of it.
  EXPECT_DOUBLE_EQ(switched_at, 14.0);
  EXPECT_EQ(fusion.current().context, "indoor");
  EXPECT_EQ(fusion.current().source, "b");
  EXPECT_EQ(sc->last_context, "indoor");
  EXPECT_HAS(fusion.classifier_disabled_reason(), "classify failed: scripted (at t = 30.000 s)");
  EXPECT_HAS(fusion.last_proposal().status, "disabled: ");
}

}  // namespace
}  // namespace pdrnav
