// Context switching and heading fusion with scripted aids (no plugins involved).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "pdrnav/aiding/context_manager.hpp"
#include "pdrnav/aiding/heading_fusion.hpp"

namespace pdrnav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

class ScriptedAid : public HeadingAid {
 public:
  ScriptedAid(std::string name, HeadingOutput::Kind kind, double value) : name_(std::move(name)), kind_(kind), value_(value) {}
  const std::string& instance_name() const override { return name_; }
  const std::string& type() const override { return type_; }
  void seed(double h, double v) override {
    seeded_heading = h;
    seeded_variance = v;
    ++seeds;
  }
  void set_active(bool a) override { active = a; }
  HeadingOutput on_footfall(const Footfall&, std::span<const NavigatedSample>, double, double, bool,
                            std::span<const AidReport> earlier) override {
    ++calls;
    heard.clear();
    for (const AidReport& r : earlier) heard.push_back(*r.instance + (r.active ? "+" : "-") + std::to_string(r.output->heading_rad));
    HeadingOutput o;
    o.kind = kind_;
    o.heading_rad = value_;
    o.variance_rad2 = 1e-4;
    return o;
  }
  double seeded_heading = -1, seeded_variance = -1;
  int seeds = 0, calls = 0;
  bool active = false;
  std::vector<std::string> heard;  // the earlier aids at the last footfall: name, active, heading

 private:
  std::string name_, type_ = "scripted";
  HeadingOutput::Kind kind_;
  double value_;
};

ContextConfig two_contexts() {
  ContextConfig c;
  c.initial = "outdoor";
  c.active["outdoor"] = {"a"};
  c.active["indoor"] = {"b"};
  return c;
}

Footfall footfall(double t, double heading_deg) {
  Footfall f;
  f.t = t;
  f.heading_rad = heading_deg * kDeg;
  f.step = Eigen::Vector3d(0, 0.7, 0);
  return f;
}

TEST(ContextTimeline, ParsesAndRejectsBadItems) {
  const auto tl = parse_context_timeline("0:outdoor,600:indoor,900.5:tunnel");
  ASSERT_EQ(tl.size(), 3u);
  EXPECT_DOUBLE_EQ(tl[2].t, 900.5);
  EXPECT_EQ(tl[1].context, "indoor");
  EXPECT_THROW(parse_context_timeline("0outdoor"), std::invalid_argument);
  EXPECT_THROW(parse_context_timeline("10:indoor,5:outdoor"), std::invalid_argument);
  EXPECT_THROW(parse_context_timeline("x:indoor"), std::invalid_argument);
}

TEST(ContextManager, TimelineSwitchesAtTheFirstFootfallAfterEachTime) {
  ContextManager m(two_contexts());
  m.set_timeline(parse_context_timeline("0:outdoor,10:indoor,20:outdoor"), 100.0);
  EXPECT_FALSE(m.update(101));
  EXPECT_FALSE(m.update(109.9));
  EXPECT_TRUE(m.update(110.2));
  EXPECT_EQ(m.current(), "indoor");
  EXPECT_EQ(m.active_instances(), std::vector<std::string>{"b"});
  EXPECT_TRUE(m.update(121));
  EXPECT_EQ(m.current(), "outdoor");
  EXPECT_THROW(m.request("lunar"), std::invalid_argument);
}

// A classifier that flickers for 10 s, then says indoor steadily.
std::string flickering_proposal(double t) {
  if (t < 10) return static_cast<int>(t) % 2 ? "indoor" : "outdoor";
  return "indoor";
}

TEST(ContextManager, AutomaticSourceNeedsHysteresisAndDwell) {
  ContextConfig c = two_contexts();
  c.hysteresis_s = 3.0;
  c.min_dwell_s = 5.0;
  ContextManager m(c);
  int switches = 0;
  double switched_at = -1;
  for (double t = 0; t < 30; t += 0.5) {
    // The proposal made at the previous footfall is weighed at this one.
    m.set_proposal(flickering_proposal(t), 1.0);
    if (m.update(t)) {
      ++switches;
      switched_at = t;
    }
  }
  // The flicker never lasts 3 s; the steady "indoor" from 9 s does (switch at 9 + 3).
  EXPECT_EQ(switches, 1);
  EXPECT_DOUBLE_EQ(switched_at, 12.0);
  EXPECT_EQ(m.current(), "indoor");
}

TEST(ContextManager, LowConfidenceIsNoOpinion) {
  ContextConfig c = two_contexts();
  c.hysteresis_s = 1.0;
  c.min_dwell_s = 0.0;
  c.min_confidence = 0.6;
  ContextManager m(c);
  for (double t = 0; t < 10; t += 0.5) {
    m.set_proposal("indoor", 0.59);
    EXPECT_FALSE(m.update(t));
  }
  m.set_proposal("indoor", 0.6);
  m.update(10.0);
  m.set_proposal("indoor", 0.6);
  EXPECT_TRUE(m.update(11.0));
  EXPECT_EQ(m.current(), "indoor");
}

TEST(ContextManager, CommandOverridesTheClassifierUntilAuto) {
  ContextConfig c = two_contexts();
  c.hysteresis_s = 1.0;
  c.min_dwell_s = 0.0;
  ContextManager m(c);
  m.set_timeline(parse_context_timeline("5:outdoor,20:auto"), 0.0);
  auto at = [&](double t) {
    m.set_proposal("indoor", 1.0);
    return m.update(t);
  };
  for (double t = 0; t < 5.0; t += 0.5) at(t);
  EXPECT_EQ(m.current(), "indoor");  // automatic until the first command
  EXPECT_TRUE(m.automatic());
  for (double t = 5.0; t < 20.0; t += 0.5) at(t);
  // From 5 s the operator's "outdoor" stands, whatever the classifier says.
  EXPECT_EQ(m.current(), "outdoor");
  EXPECT_FALSE(m.automatic());
  at(20.0);  // handed back; the context stays until the proposal has persisted
  EXPECT_TRUE(m.automatic());
  EXPECT_EQ(m.current(), "outdoor");
  for (double t = 20.5; t < 22.0; t += 0.5) at(t);
  EXPECT_EQ(m.current(), "indoor");
  EXPECT_THROW(m.set_timeline(parse_context_timeline("0:autox"), 0.0), std::invalid_argument);
  EXPECT_NO_THROW(m.request("auto"));
}

TEST(HeadingFusion, EachAidHearsTheAidsBeforeItAtThisFootfall) {
  std::vector<std::unique_ptr<HeadingAid>> aids;
  aids.push_back(std::make_unique<ScriptedAid>("a", HeadingOutput::Kind::heading_correction, 0.25));
  aids.push_back(std::make_unique<ScriptedAid>("b", HeadingOutput::Kind::heading_correction, 0.5));
  aids.push_back(std::make_unique<ScriptedAid>("c", HeadingOutput::Kind::heading_correction, 0.75));
  std::vector<ScriptedAid*> s;
  for (auto& a : aids) s.push_back(static_cast<ScriptedAid*>(a.get()));
  ContextManager m(two_contexts());
  HeadingFusion fusion(std::move(aids), std::move(m));
  fusion.on_footfall(footfall(1, 30), {});
  EXPECT_TRUE(s[0]->heard.empty());
  EXPECT_EQ(s[1]->heard, std::vector<std::string>{"a+" + std::to_string(0.25)});
  // This footfall's outputs, with the context's active flags (c is in no context).
  EXPECT_EQ(s[2]->heard, (std::vector<std::string>{"a+" + std::to_string(0.25), "b-" + std::to_string(0.5)}));
}

TEST(HeadingFusion, AppliesTheActiveAidAndSeedsAtHandover) {
  std::vector<std::unique_ptr<HeadingAid>> aids;
  aids.push_back(std::make_unique<ScriptedAid>("a", HeadingOutput::Kind::heading_correction, 0.0));
  aids.push_back(std::make_unique<ScriptedAid>("b", HeadingOutput::Kind::heading_correction, 5 * kDeg));
  auto* a = static_cast<ScriptedAid*>(aids[0].get());
  auto* b = static_cast<ScriptedAid*>(aids[1].get());
  ContextManager m(two_contexts());
  m.set_timeline(parse_context_timeline("0:outdoor,10:indoor"), 0.0);
  HeadingFusion fusion(std::move(aids), std::move(m));
  EXPECT_TRUE(a->active);
  EXPECT_FALSE(b->active);

  const FusedHeading& h1 = fusion.on_footfall(footfall(1, 30), {});
  EXPECT_NEAR(h1.heading_rad, 30 * kDeg, 1e-12);
  EXPECT_EQ(h1.source, "a");
  EXPECT_EQ(h1.context, "outdoor");
  // Shadow mode: the inactive aid is called as well.
  EXPECT_EQ(b->calls, 1);

  const FusedHeading& h2 = fusion.on_footfall(footfall(11, 32), {});
  EXPECT_TRUE(h2.switched);
  EXPECT_EQ(h2.context, "indoor");
  EXPECT_EQ(h2.source, "b");
  EXPECT_TRUE(b->active);
  EXPECT_FALSE(a->active);
  // b was seeded with the fused heading before the switch (PDR 32 deg + a's correction 0).
  EXPECT_NEAR(b->seeded_heading, 32 * kDeg, 1e-12);
  // The heading moved by exactly b's correction relative to a's.
  EXPECT_NEAR(h2.heading_rad, 37 * kDeg, 1e-12);
}

TEST(HeadingFusion, AbsoluteHeadingBecomesACorrectionAndIsHeldWhenSilent) {
  std::vector<std::unique_ptr<HeadingAid>> aids;
  aids.push_back(std::make_unique<ScriptedAid>("a", HeadingOutput::Kind::absolute_heading, 350 * kDeg));
  aids.push_back(std::make_unique<ScriptedAid>("b", HeadingOutput::Kind::none, 0));
  ContextManager m(two_contexts());
  m.set_timeline(parse_context_timeline("0:outdoor,10:indoor"), 0.0);
  HeadingFusion fusion(std::move(aids), std::move(m));
  const FusedHeading& h1 = fusion.on_footfall(footfall(1, 10), {});
  EXPECT_NEAR(h1.correction_rad, -20 * kDeg, 1e-12);  // wraps through north
  EXPECT_NEAR(h1.heading_rad, 350 * kDeg, 1e-12);
  const FusedHeading& h2 = fusion.on_footfall(footfall(12, 15), {});
  // b says nothing: the last correction is held, so the heading follows the PDR increment.
  EXPECT_NEAR(h2.heading_rad, 355 * kDeg, 1e-12);
  EXPECT_EQ(h2.source, "a");
}

}  // namespace
}  // namespace pdrnav
