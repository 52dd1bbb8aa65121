// GapBridge on a synthetic gait whose continuation is known: a periodic "stride" signal.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "pdrnav/core/gap_bridge.hpp"
#include "synthetic_gait.hpp"

namespace pdrnav {
namespace {

constexpr double kDt = 0.005;

ImuSample gait(double t, double period) { return testing::synthetic_gait(t, period); }

struct Walk {
  GapBridge bridge;
  // Remembers the gait up to t_end, with a footfall at the end of each period (phase 0.4 is
  // the stance's end here: any fixed phase does).
  void walk(double t_end, double period) {
    bridge.reset(kDt, 5.0);
    double next_footfall = 0.4 * period;
    for (double t = 0.0; t <= t_end + 1e-9; t += kDt) {
      bridge.remember(gait(t, period));
      if (t >= next_footfall) {
        bridge.note_footfall(t);
        next_footfall += period;
      }
    }
  }
};

// The largest rate error of the filled samples against the gait that went on.
double worst_gyro_error(const std::vector<ImuSample>& filled, double period) {
  double worst = 0.0;
  for (const ImuSample& s : filled) worst = std::max(worst, (s.gyro - gait(s.t, period).gyro).norm());
  return worst;
}

std::vector<ImuSample> after(double t1, double period, std::size_t n) {
  std::vector<ImuSample> a;
  for (std::size_t i = 0; i < n; ++i) a.push_back(gait(t1 + static_cast<double>(i) * kDt, period));
  return a;
}

TEST(GapBridge, ASteadyGaitIsContinuedAcrossTheGap) {
  Walk w;
  const double period = 1.1;
  w.walk(10.0, period);
  EXPECT_NEAR(w.bridge.stride_period(), period, 2 * kDt);
  for (double gap : {0.1, 0.3, 0.6, 1.05}) {
    std::vector<ImuSample> filled;
    const double t1 = 10.0 + gap;
    ASSERT_TRUE(w.bridge.fill(after(t1, period, w.bridge.samples_to_match()), false, filled)) << gap;
    ASSERT_FALSE(filled.empty());
    EXPECT_NEAR(filled.front().t, 10.0 + kDt, 1e-9);
    EXPECT_GT(filled.back().t, t1 - 1.5 * kDt);
    EXPECT_LT(filled.back().t, t1 - 0.4 * kDt);
    EXPECT_FALSE(filled.front().has_mag);
    // The gait peaks at 6 rad/s; the template is the same gait, resampled.
    EXPECT_LT(worst_gyro_error(filled, period), 0.3) << gap;
  }
}

// The footfalls said 1.1 s, the walker slowed to 1.2 s in the gap: the samples after it fix
// the phase, so the filled stride ends where the real one resumes.
TEST(GapBridge, ACadenceThatChangedInTheGapIsMatchedAtItsEnd) {
  Walk w;
  w.walk(10.0, 1.1);
  const double gap = 0.67;  // resumes mid-swing
  // After the gap the gait runs 1.2 s strides, continuing from the phase it had at t = 10.
  const double t1 = 10.0 + gap;
  const double phase_at_t1 = std::fmod(10.0, 1.1) / 1.1 + gap / 1.2;
  std::vector<ImuSample> a;
  for (std::size_t i = 0; i < w.bridge.samples_to_match(); ++i) {
    const double t = t1 + static_cast<double>(i) * kDt;
    ImuSample s = gait((phase_at_t1 + (t - t1) / 1.2) * 1.1, 1.1);
    s.t = t;
    a.push_back(s);
  }
  std::vector<ImuSample> filled;
  ASSERT_TRUE(w.bridge.fill(a, false, filled));
  // The last filled sample continues into the first real one.
  ImuSample end = gait((phase_at_t1 - kDt / 1.2) * 1.1, 1.1);
  EXPECT_LT((filled.back().gyro - end.gyro).norm(), 0.5);
  // Played at real time (no matching at the end), it would be off by 0.055 s of phase.
  ImuSample unmatched = gait(std::fmod(filled.back().t, 1.1), 1.1);
  EXPECT_GT((unmatched.gyro - end.gyro).norm(), 1.0);
}

TEST(GapBridge, WhatItDoesNotBridge) {
  Walk w;
  w.walk(10.0, 1.1);
  std::vector<ImuSample> filled;
  EXPECT_FALSE(w.bridge.fill(after(11.3, 1.1, 21), false, filled)) << "longer than a stride";
  EXPECT_FALSE(w.bridge.fill(after(16.0, 1.1, 21), true, filled)) << "longer than max_bridge_s";
  EXPECT_TRUE(filled.empty());

  // Walking with no stride period yet (no footfalls): nothing to repeat.
  GapBridge fresh;
  fresh.reset(kDt, 5.0);
  for (double t = 0.0; t < 3.0; t += kDt) fresh.remember(gait(t, 1.1));
  EXPECT_EQ(fresh.stride_period(), 0.0);
  EXPECT_FALSE(fresh.fill(after(3.3, 1.1, 21), false, filled));

  // A foot that stands is held at the mean of its last samples, not at the last one (whose
  // noise, repeated, would integrate into a turn).
  GapBridge standing;
  standing.reset(kDt, 5.0);
  int k = 0;
  for (double t = 0.0; t < 3.0; t += kDt, ++k) {
    ImuSample s;
    s.t = t;
    s.gyro.z() = k % 2 ? 0.02 : -0.02;
    s.accel.z() = 9.8;
    standing.remember(s);
  }
  ASSERT_TRUE(standing.fill(after(3.3, 1.1, 21), true, filled));
  ASSERT_FALSE(filled.empty());
  for (const ImuSample& s : filled) {
    EXPECT_LT(std::abs(s.gyro.z()), 0.002);
    EXPECT_NEAR(s.accel.z(), 9.8, 1e-9);
  }

  // A walker who stopped 5 s ago has no stride period any more.
  Walk stopped;
  stopped.walk(10.0, 1.1);
  for (double t = 10.0 + kDt; t < 15.0; t += kDt) {
    ImuSample s;
    s.t = t;
    s.accel.z() = 9.8;
    stopped.bridge.remember(s);
  }
  EXPECT_EQ(stopped.bridge.stride_period(), 0.0);
}

}  // namespace
}  // namespace pdrnav
