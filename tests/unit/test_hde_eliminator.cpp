// Heuristic drift elimination as a whole (plugins/hde, the class behind the plugin) on
// synthetic walks with known truth (hde_test_walk.hpp): a rectilinear building with a
// constant gyro drift, what must be left alone (45-deg wings, the diagonals of a hall, loops
// and S-curves), refusals and the suspension, the learned and the configured grid, tunnels
// in straight-path mode (a straight with drift, a 300-m bend), shadow mode and rests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "hde_test_walk.hpp"
#include "pdrnav/hde/heading_drift_eliminator.hpp"

using namespace pdrnav::hde;
using namespace hde_test;


namespace {

// Laps of a 30 x 20 m rectangle whose corridors run at `grid_deg`.
Path rectangle_laps(double grid_deg, int laps) {
  Path p;
  for (int i = 0; i < laps; ++i) {
    p.straight(grid_deg, 30).corner(grid_deg, grid_deg + 90).straight(grid_deg + 90, 20);
    p.corner(grid_deg + 90, grid_deg + 180).straight(grid_deg + 180, 30).corner(grid_deg + 180, grid_deg + 270);
    p.straight(grid_deg + 270, 20).corner(grid_deg + 270, grid_deg);
  }
  return p;
}

// Indices [from, to) of the straight legs of a record (runs of equal true direction).
std::vector<std::pair<std::size_t, std::size_t>> legs(const std::vector<FootfallRecord>& r, std::size_t min_len = 8) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  std::size_t a = 0;
  for (std::size_t i = 1; i <= r.size(); ++i) {
    if (i == r.size() || std::abs(wrap_pi(r[i].true_dir - r[a].true_dir)) > 1e-9) {
      if (i - a >= min_len) out.emplace_back(a, i);
      a = i;
    }
  }
  return out;
}

int measured_between(const std::vector<FootfallRecord>& r, std::size_t from, std::size_t to) {
  int n = 0;
  for (std::size_t i = from; i < to; ++i) n += r[i].out.measured ? 1 : 0;
  return n;
}

}  // namespace

namespace {
// A PDR that drifts at drift_deg_h, its noise drawn from seed.
WalkErrors drifting(double drift_deg_h, unsigned seed) {
  WalkErrors e;
  e.drift_deg_h = drift_deg_h;
  e.seed = seed;
  return e;
}

// f(drift_deg_h, seed) over drifts of +-150 deg/h and seeds 1-4 each: the mean and the
// largest of its absolute values.
struct Spread {
  double mean = 0.0, worst = 0.0;
};
template <class F>
Spread over_drifts_and_seeds(F f) {
  Spread s;
  for (double drift : {150.0, -150.0})
    for (unsigned seed = 1; seed <= 4; ++seed) {
      const double e = std::abs(f(drift, seed));
      s.worst = std::max(s.worst, e);
      s.mean += e / 8.0;
    }
  return s;
}

// That spread, printed by `figures` (a format for the mean and the worst), each below a limit.
template <class F>
void expect_over_drifts_and_seeds(F f, const char* figures, double mean_below, double worst_below) {
  const Spread e = over_drifts_and_seeds(f);
  std::printf("[ figures  ] ");
  std::printf(figures, e.mean, e.worst);
  std::printf("\n");
  EXPECT_LT(e.mean, mean_below);
  EXPECT_LT(e.worst, worst_below);
}

// The worst error of the walked direction (deg) over 10-stride windows (every 5 strides)
// from record `from` to the end.
double worst_window_error_deg(const std::vector<FootfallRecord>& r, std::size_t from) {
  double worst = 0.0;
  for (std::size_t i = from; i + 10 <= r.size(); i += 5) worst = std::max(worst, std::abs(leg_error(r, i, i + 10)));
  return worst / kDeg;
}

// A tunnel: a straight at 80 deg, a bend (300 m radius through 40 deg unless told: 209 m,
// 0.19 deg per metre), a straight at 80 deg + the bend's angle; where the bend and the second
// straight begin.
struct BendTunnel {
  Path path;
  std::size_t bend = 0, after = 0;
};
BendTunnel bend_tunnel(double before_m, double after_m, double radius_m = 300, double angle_deg = 40) {
  BendTunnel t;
  t.path.straight(80, before_m);
  t.bend = t.path.dirs.size();
  t.path.arc(80, radius_m, angle_deg);
  t.after = t.path.dirs.size();
  t.path.straight(80 + angle_deg, after_m);
  return t;
}
}  // namespace

TEST(HdeEliminator, RectilinearWalkWithConstantDriftStaysOnTheGrid) {
  // 22 laps (2.2 km, 31 min) with a 30 deg/h drift: 15.5 deg uncorrected at the end.
  HeadingDriftEliminator aid(default_params());
  Host host(aid);
  WalkErrors e;
  e.drift_deg_h = 30.0;
  Pdr pdr(e);
  const auto r = walk(rectangle_laps(20.0, 22), pdr, host);
  EXPECT_GT(pdr.heading_error(pdr.t()) / kDeg, 15.0);
  ASSERT_TRUE(aid.grid().known());
  // The relative frame starts with no error, so the learned grid is the walk's own.
  EXPECT_NEAR(wrap_pi(aid.grid().reference_rad() - 20.0 * kDeg) / kDeg, 0.0, 1.0);
  // After the first lap, every straight leg's walked direction is within 1 deg of the truth
  // (means over legs, both halves of the walk).
  double worst = 0.0;
  for (auto [a, b] : legs(r))
    if (r[a].t > 120.0) worst = std::max(worst, std::abs(leg_error(r, a, b)));
  EXPECT_LT(worst / kDeg, 1.0);
  // The drift state found the drift: the PDR gains +30 deg/h, so dc/dt is -30 deg/h.
  EXPECT_NEAR(aid.filter().drift_rad_s() / kDeg * 3600.0, -30.0, 15.0);
  EXPECT_EQ(aid.statistics().refusals, 0u);
  EXPECT_FALSE(aid.suspended());
}

TEST(HdeEliminator, FortyFiveDegreeLegIsLeftAlone) {
  HeadingDriftEliminator aid(default_params());
  Host host(aid);
  WalkErrors e;
  e.drift_deg_h = 20.0;
  Pdr pdr(e);
  Path p = rectangle_laps(0.0, 2);
  p.corner(0, 45).straight(45, 40).corner(45, 90).straight(90, 20);
  const auto r = walk(p, pdr, host);
  const auto l = legs(r);
  // The 45-deg wing is the second-to-last leg.
  const auto [a, b] = l[l.size() - 2];
  ASSERT_NEAR(r[a].true_dir / kDeg, 45.0, 1e-9);
  EXPECT_EQ(measured_between(r, a, b), 0);
  for (std::size_t i = a + 4; i < b; ++i) EXPECT_EQ(r[i].out.state, HdeState::off_grid) << i;
  // Its correction moves only with the drift rate (20 deg/h * 34 s = 0.2 deg).
  EXPECT_LT(std::abs(wrap_pi(r[b - 1].correction - r[a].correction)) / kDeg, 0.3);
  // The wing's walked direction keeps the error it had, it is not bent onto 0 or 90.
  EXPECT_LT(std::abs(leg_error(r, a + 4, b)) / kDeg, 1.0);
}

TEST(HdeEliminator, DiagonalsOfAnOpenHallAreNotSnapped) {
  HeadingDriftEliminator aid(default_params());
  Host host(aid);
  WalkErrors e;
  e.drift_deg_h = 20.0;
  Pdr pdr(e);
  Path p = rectangle_laps(0.0, 2);
  const std::size_t hall = p.dirs.size();
  // Crossings of an open hall at directions 17-40 deg away from the corridors.
  const double crossings[] = {17, 64, 152, 233, 301, 118, 23, 207};
  double previous = 0.0;
  for (double d : crossings) {
    p.corner(previous, d).straight(d, 25);
    previous = d;
  }
  // After three crossings off the grid the hall reads "not rectilinear": a fourth that
  // happens to line up (3 deg off east) is not snapped either.
  p.corner(previous, 93).straight(93, 25);
  const auto r = walk(p, pdr, host);
  EXPECT_EQ(measured_between(r, hall, r.size()), 0);
  EXPECT_EQ(r.back().out.state, HdeState::suspended);
  EXPECT_NE(r.back().out.status.find("not rectilinear"), std::string::npos) << r.back().out.status;
  EXPECT_EQ(aid.statistics().suspensions, 1u);
  // Nothing bent the heading: over the hall the correction moves only with the drift rate.
  const double dt_h = (r.back().t - r[hall].t) / 3600.0;
  const double expected = aid.filter().drift_rad_s() * 3600.0 * dt_h;
  EXPECT_NEAR(wrap_pi(r.back().correction - r[hall].correction) / kDeg, expected / kDeg, 0.3);
}

TEST(HdeEliminator, LoopsAndSCurvesAreNotBent) {
  HeadingDriftEliminator aid(default_params());
  Host host(aid);
  WalkErrors e;
  e.drift_deg_h = 20.0;
  Pdr pdr(e);
  Path p = rectangle_laps(0.0, 2);
  const std::size_t curvy = p.dirs.size();
  // Two tight loops (2.5 m radius), then an S-curve weaving +-25 deg around north, then a
  // long gentle arc of 40 m radius through north (a curved atrium).
  p.arc(0, 2.5, 360).arc(0, 2.5, -360);
  for (int i = 0; i < 60; ++i) p.dirs.push_back(25.0 * kDeg * std::sin(2.0 * std::numbers::pi * i / 12.0));
  p.arc(-40, 40, 80);
  const auto r = walk(p, pdr, host);
  const double before = r[curvy - 1].correction;
  double worst = 0.0;
  for (std::size_t i = curvy; i < r.size(); ++i) {
    const double drift = aid.filter().drift_rad_s() * (r[i].t - r[curvy - 1].t);
    worst = std::max(worst, std::abs(wrap_pi(r[i].correction - before - drift)));
  }
  // Whatever the curvy part measured, it moved the heading by less than half a degree.
  EXPECT_LT(worst / kDeg, 0.5);
}

TEST(HdeEliminator, RefusalsSuspendThenAlignedLegsResume) {
  HdeParams p = default_params();
  p.max_leg_error_rad = 10.0 * kDeg;  // so that the sigma gate, not the error bound, decides
  HeadingDriftEliminator aid(p);
  Host host(aid);
  WalkErrors e;
  e.drift_deg_h = 10.0;
  e.heading_walk_deg2_s = 0.0;
  Pdr pdr(e);
  // The filter becomes as sure of the heading as legs allow (about 1 deg: the walker's path
  // scatter), then a wing skewed by 9 deg: within max_leg_error, beyond 3 sigma.
  // (The laps end with the corner into north; the wing is entered from it.)
  Path path = rectangle_laps(0.0, 4);
  const std::size_t wing = path.dirs.size();
  path.straight(9, 20).corner(9, 99).straight(99, 20).corner(99, 189).straight(189, 20);
  path.corner(189, 279).straight(279, 20);
  const std::size_t back = path.dirs.size();
  path.corner(279, 0);
  const Path laps = rectangle_laps(0.0, 1);
  path.dirs.insert(path.dirs.end(), laps.dirs.begin(), laps.dirs.end());
  const auto r = walk(path, pdr, host);

  EXPECT_GE(aid.statistics().refusals, 3u);
  EXPECT_EQ(aid.statistics().suspensions, 1u);
  // The wing's legs were never snapped, and from the third refusal on it reads suspended.
  EXPECT_EQ(measured_between(r, wing, back), 0);
  bool suspended_seen = false;
  for (std::size_t i = wing; i < back; ++i)
    if (r[i].out.state == HdeState::suspended) {
      suspended_seen = true;
      EXPECT_TRUE(r[i].out.degraded);
      EXPECT_NE(r[i].out.status.find("not rectilinear"), std::string::npos) << r[i].out.status;
    }
  EXPECT_TRUE(suspended_seen);
  // Back on the grid: three lined-up legs resume, and the rest is snapped again.
  EXPECT_FALSE(aid.suspended());
  EXPECT_GT(measured_between(r, back + 60, r.size()), 0);
  EXPECT_LT(std::abs(leg_error(r, r.size() - 10, r.size())) / kDeg, 1.0);
}

// A round promenade of 30 m radius in a rectilinear building turns 2.5 deg a stride: its
// pieces pass as legs for a few strides, off the grid, before the spread test ends them.
// Three such pieces once suspended HDE, and with the heading drifting while suspended the
// building's legs never lined up again. Off-grid legs count only from twice a leg's strides.
TEST(HdeEliminator, APromenadesCurveDoesNotSuspendTheGrid) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    HeadingDriftEliminator aid(default_params());
    Host host(aid);
    Pdr pdr(drifting(60.0, seed));
    Path p;
    p.straight(35, 30).corner(35, 125).straight(125, 30);
    for (int k = 0; k < 3; ++k) p.arc(125 + 120 * k, 30, 120);
    p.straight(125, 40).corner(125, 215).straight(215, 30);
    const std::vector<FootfallRecord> r = walk(p, pdr, host);
    ASSERT_TRUE(aid.grid().known()) << seed;
    EXPECT_FALSE(aid.suspended()) << seed;
    EXPECT_GT(measured_between(r, r.size() - 20, r.size()), 0) << seed;
    EXPECT_LT(std::abs(leg_error(r, r.size() - 15, r.size())) / kDeg, 1.5) << seed;
  }
}

TEST(HdeEliminator, BuildingOrientationIsLearnedFromTheFirstLegs) {
  HeadingDriftEliminator aid(default_params());
  Host host(aid);
  WalkErrors e;
  e.mount_yaw_deg = -12.0;  // body x is not the walking direction: the grid comes from the strides
  Pdr pdr(e);
  Path p;
  p.straight(35, 25);
  const std::size_t first = p.dirs.size();
  p.corner(35, 125).straight(125, 15);
  std::vector<FootfallRecord> r;
  for (std::size_t i = 0; i < p.dirs.size(); ++i) {
    r.push_back(host.step(pdr.footfall(p.dirs[i]), p.dirs[i]));
    if (i < first) {
      EXPECT_FALSE(r.back().out.has_correction) << i;  // one leg is not a grid
      EXPECT_EQ(r.back().out.state, HdeState::learning);
      EXPECT_TRUE(r.back().out.not_ready);
    }
  }
  ASSERT_TRUE(aid.grid().known());
  EXPECT_EQ(aid.grid().source(), GridSource::learned);
  EXPECT_NEAR(wrap_pi(aid.grid().reference_rad() - 35.0 * kDeg) / kDeg, 0.0, 1.5);
  EXPECT_TRUE(r.back().out.has_correction);
  EXPECT_EQ(r.back().out.state, HdeState::snapping);
}

// The heading is best known where a leg begins (at the door, the magnetometer's last fix) and
// drifts along it: a 120-m first corridor at 150 deg/h ends 4 deg off. The grid takes each
// leg's direction at its start, fitted with the drift along it; a mean over the leg would be
// its middle's, 2 deg off (and a mean-based grid was, 1.9 deg here).
// The heading is best known where a leg begins (at the door, the magnetometer's last fix) and
// drifts along it: a 120-m first corridor at 150 deg/h ends 4 deg off. The grid takes each
// leg's direction at its start, fitted with the drift along it; a mean over the leg would be
// its middle's, 2 deg off: the mean-based grid was 2.7-3.5 deg off on seeds 1-5, this one is
// 0.8-1.6 (the second leg, 25 m walked 4 deg off with a 2.2-deg sigma, pulls by its weight).
TEST(HdeEliminator, TheGridTakesALongLegsDirectionWhereItBegan) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    HeadingDriftEliminator aid(default_params());
    Host host(aid);
    WalkErrors e = drifting(150.0, seed);
    e.heading_walk_deg2_s = 0.05;
    Pdr pdr(e);
    Path p;
    p.straight(35, 120).corner(35, 125).straight(125, 25);
    const std::vector<FootfallRecord> r = walk(p, pdr, host);
    ASSERT_TRUE(aid.grid().known()) << seed;
    EXPECT_NEAR(wrap_pi(aid.grid().reference_rad() - 35.0 * kDeg) / kDeg, 0.0, 1.8) << seed;
    EXPECT_GT(std::abs(pdr.heading_error(r.back().t)) / kDeg, 4.0);  // the drift was there to mislead
  }
}

// With an absolute heading (the magnetometer's fix at the door), one straight leg of
// first_leg_m (30 m) makes the grid, its direction fitted at its start: a long first corridor
// is snapped from there on instead of drifting until a second direction is walked. Not before
// 30 m (an entrance hall's diagonal is shorter), and never in a frame relative to the start
// (LegsAlongOneDirectionDoNotMakeAGrid).
TEST(HdeEliminator, AnAbsoluteHeadingAndOneLongLegMakeTheGrid) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    HeadingDriftEliminator aid(default_params());
    Host host(aid);
    host.set_absolute(true);
    Pdr pdr(drifting(150.0, seed));
    Path corridor;
    corridor.straight(35, 180);
    std::vector<FootfallRecord> r;
    double known_at_m = -1.0;
    for (std::size_t i = 0; i < corridor.dirs.size(); ++i) {
      r.push_back(host.step(pdr.footfall(corridor.dirs[i]), corridor.dirs[i]));
      if (known_at_m < 0 && aid.grid().known()) known_at_m = (i + 1) * Path::kStride;
    }
    ASSERT_TRUE(aid.grid().known()) << seed;
    EXPECT_EQ(aid.grid().source(), GridSource::first_leg);
    EXPECT_GE(known_at_m, 30.0) << seed;
    EXPECT_LT(known_at_m, 40.0) << seed;
    EXPECT_NEAR(wrap_pi(aid.grid().reference_rad() - 35.0 * kDeg) / kDeg, 0.0, 1.0) << seed;
    // The corridor's end is held (the PDR alone is over 5 deg off there).
    EXPECT_GT(std::abs(pdr.heading_error(r.back().t)) / kDeg, 5.0);
    EXPECT_LT(std::abs(leg_error(r, r.size() - 20, r.size())) / kDeg, 1.5) << seed;
  }
}

TEST(HdeEliminator, LegsAlongOneDirectionDoNotMakeAGrid) {
  // A long straight split by stops, and the way back: no second direction, no grid.
  HeadingDriftEliminator aid(default_params());
  Host host(aid);
  Pdr pdr(WalkErrors{});
  for (int k = 0; k < 3; ++k) {
    Path p;
    p.straight(80, 40);
    for (double d : p.dirs) host.step(pdr.footfall(d), d);
    host.step(pdr.footfall(80.0 * kDeg, 0.1), 80.0 * kDeg);  // a shuffle: the leg ends
  }
  EXPECT_FALSE(aid.grid().known());
}

TEST(HdeEliminator, ConfiguredBuildingHeadingIsUsedOnceTheHeadingIsAbsolute) {
  HdeParams p = default_params();
  p.building_heading_rad = 35.0 * kDeg;
  HeadingDriftEliminator aid(p);
  Host host(aid);
  host.set_absolute(true);
  // The fused heading came in absolute but 4 deg off, and says so (a magnetometer heading
  // near a building, 3 deg sigma).
  WalkErrors e;
  e.initial_sigma_deg = 3.0;
  Pdr pdr(e);
  pdr.rest_correction(4.0 * kDeg);
  const auto r = walk(rectangle_laps(35.0, 2), pdr, host);
  EXPECT_EQ(aid.grid().source(), GridSource::configured);
  EXPECT_TRUE(r[4].out.has_correction);  // no learning: the first leg is snapped
  EXPECT_EQ(r[4].out.state, HdeState::snapping);
  // Each leg takes its share (the walker's path scatter is 1.5 deg); by the second lap the
  // heading is on the building.
  const auto l = legs(r);
  EXPECT_LT(std::abs(leg_error(r, l.back().first, l.back().second)) / kDeg, 1.0);
  EXPECT_LT(std::abs(leg_error(r, 0, 8)) / kDeg, 4.0);
}

TEST(HdeEliminator, StraightTunnelWithDriftIsCorrected) {
  // 2.3 km of straight tunnel at 1.2 m/s with a 40 deg/h drift: 21 deg uncorrected.
  HeadingDriftEliminator aid(default_params(Mode::straight_path));
  Host host(aid);
  WalkErrors e;
  e.drift_deg_h = 40.0;
  Pdr pdr(e);
  Path p;
  p.straight(80, 2300);
  const auto r = walk(p, pdr, host);
  EXPECT_GT(pdr.heading_error(pdr.t()) / kDeg, 20.0);
  // From the first stretch on (a curvature window, 90 m: before it nothing is measured).
  double worst = 0.0;
  for (std::size_t i = 80; i + 20 < r.size(); i += 20) worst = std::max(worst, std::abs(leg_error(r, i, i + 20)));
  EXPECT_LT(worst / kDeg, 1.0);
  EXPECT_NEAR(aid.filter().drift_rad_s() / kDeg * 3600.0, -40.0, 10.0);
}

TEST(HdeEliminator, TunnelBendOf300MetresRadiusIsNotFlattened) {
  // 300 m straight, a 300-m radius bend through 40 deg (209 m, 0.19 deg per metre), 400 m
  // straight; a 30 deg/h drift.
  HeadingDriftEliminator aid(default_params(Mode::straight_path));
  Host host(aid);
  WalkErrors e;
  e.drift_deg_h = 30.0;
  Pdr pdr(e);
  const BendTunnel t = bend_tunnel(300, 400);
  const std::size_t bend = t.bend;
  const auto r = walk(t.path, pdr, host);
  EXPECT_GE(aid.statistics().legs_snapped, 2u);  // a stretch before the bend, one after
  // Through the bend and after it, the walked direction follows the true one: a flattened
  // bend would leave up to 40 deg here.
  double worst = 0.0;
  for (std::size_t i = bend; i + 10 < r.size(); i += 10) worst = std::max(worst, std::abs(leg_error(r, i, i + 10)));
  EXPECT_LT(worst / kDeg, 2.0);
  EXPECT_LT(std::abs(leg_error(r, r.size() - 40, r.size())) / kDeg, 1.0);
  // The final heading against the true curve: the drift rate carried the heading through.
  EXPECT_NEAR(wrap_pi(r.back().fused_walk_dir - 120.0 * kDeg) / kDeg, 0.0, 1.5);
}

TEST(HdeEliminator, TheCurvesLastMetresAfterItsBreakAreNotTakenForDrift) {
  // A 600-m radius bend through 20 deg (209 m, 0.095 deg per metre) between two 300-m
  // straights, a 30 deg/h drift. The bend is found once it has turned by a few degrees, and
  // the run that begins at that break may hold its last tens of metres: taken into the next
  // stretch they read as hundreds of deg/h of drift and tilt the stretch's direction. The
  // walked direction's error over the second straight, seeds 1-16: 0.69 deg on average,
  // 1.11 at worst; with those metres in the stretch, 1.35 and 2.84.
  double worst = 0.0, sum = 0.0;
  for (unsigned seed = 1; seed <= 16; ++seed) {
    HeadingDriftEliminator aid(default_params(Mode::straight_path));
    Host host(aid);
    Pdr pdr(drifting(30.0, seed));
    const BendTunnel t = bend_tunnel(300, 300, 600, 20);
    const auto r = walk(t.path, pdr, host);
    const double e = std::abs(leg_error(r, t.after + 60, r.size())) / kDeg;
    worst = std::max(worst, e);
    sum += e;
  }
  std::printf("[ figures  ] after the bend: %.2f deg on average, %.2f at worst\n", sum / 16.0, worst);
  EXPECT_LT(worst, 2.0);
  EXPECT_LT(sum / 16.0, 0.8);
}

namespace {
// A rail tunnel's disturbed magnetometer: the true heading of body x with a 5-deg offset, the
// rails' +-8 deg pattern of 35 m, and 1 deg of noise (mount yaw 7 deg, as the PDR's).
class RailMagnetometer {
 public:
  explicit RailMagnetometer(unsigned seed) : rng_(seed + 100) {}
  double heading_rad(double true_dir, double s_m) {
    return wrap_two_pi(true_dir + (7.0 + 5.0 + 8.0 * std::sin(2.0 * std::numbers::pi * s_m / 35.0) + noise_(rng_)) * kDeg);
  }

 private:
  std::mt19937 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

HdeParams tunnel_params_with_magnetometer(bool measured) {
  auto params = default_params(Mode::straight_path);
  params.use_magnetometer = true;
  params.mag_stride_sigma_rad = 40.0 * kDeg;  // the plugin's defaults
  params.mag_offset_walk_rad_sqrt_m = 0.05 * kDeg;
  params.mag_sigma_measured = measured;
  return params;
}

// A rail tunnel: 400 m straight, a 300-m radius bend through 40 deg, 400 m straight, with a
// drift that grows from 30 to 120 deg/h as the bend begins (the walker's pace changes), which
// the stretch before it cannot foresee. A RailMagnetometer, when given, weighed at the prior
// (40 deg a reading) or as the stretches measured it. The walked direction's error (deg) over
// the last stretch's strides.
enum class Magnetometer { none, prior, measured };
double tunnel_after_bend_error_deg(Magnetometer m, unsigned seed) {
  auto params = tunnel_params_with_magnetometer(m == Magnetometer::measured);
  params.use_magnetometer = m != Magnetometer::none;
  HeadingDriftEliminator aid(params);
  Host host(aid);
  Pdr pdr(drifting(30.0, seed));
  const BendTunnel t = bend_tunnel(400, 400);
  const Path& p = t.path;
  RailMagnetometer mag(seed);
  std::vector<FootfallRecord> r;
  for (std::size_t i = 0; i < p.dirs.size(); ++i) {
    if (i == t.bend) pdr.wander(120.0);
    FootfallInput in = pdr.footfall(p.dirs[i]);
    if (m != Magnetometer::none) in.mag_heading_rad = mag.heading_rad(p.dirs[i], Path::kStride * static_cast<double>(i));
    r.push_back(host.step(in, p.dirs[i]));
  }
  return leg_error(r, t.after + 40, r.size()) / kDeg;
}

// The same tunnel entered while another aid steered (a corridor's grid, the host's heading
// right to 0.5 deg, its drift to 10 deg/h): this instance is activated only where the bend begins, seeded with the
// host's heading. The magnetometer flags its field disturbed throughout, or (flagged false)
// says nothing about it. The walked direction's error (deg) over the last stretch.
double shadowed_tunnel_error_deg(bool flagged, unsigned seed) {
  HeadingDriftEliminator aid(tunnel_params_with_magnetometer(true));
  aid.set_active(false);
  Pdr pdr(drifting(30.0, seed));
  const BendTunnel t = bend_tunnel(400, 400);
  const Path& p = t.path;
  RailMagnetometer mag(seed);
  std::mt19937 rng(seed + 200);
  std::normal_distribution<double> host_noise(0.0, 0.5 * kDeg);
  const double host_variance = (0.5 * kDeg) * (0.5 * kDeg);
  auto footfall = [&](std::size_t i) {
    FootfallInput in = pdr.footfall(p.dirs[i]);
    in.mag_heading_rad = mag.heading_rad(p.dirs[i], Path::kStride * static_cast<double>(i));
    in.mag_disturbed = flagged;
    return in;
  };
  for (std::size_t i = 0; i < t.bend; ++i) {
    FootfallInput in = footfall(i);
    in.fused_heading_rad = wrap_two_pi(in.pdr_heading_rad - pdr.heading_error(in.t_s) + host_noise(rng));
    in.fused_heading_variance_rad2 = host_variance;
    in.fused_absolute = true;
    in.host_drift_rad_s = -30.0 * kDeg / 3600.0;  // the steering aid knows the drift (drift_from)
    in.host_drift_variance = std::pow(10.0 * kDeg / 3600.0, 2);
    aid.on_footfall(in);
  }
  pdr.wander(120.0);
  FootfallInput in = footfall(t.bend);
  Host host(aid);
  host.set_absolute(true);
  host.set_correction(wrap_pi(-pdr.heading_error(in.t_s)));
  aid.seed(wrap_two_pi(in.pdr_heading_rad + host.correction()), host_variance);
  aid.set_active(true);
  std::vector<FootfallRecord> r;
  r.push_back(host.step(in, p.dirs[t.bend]));
  for (std::size_t i = t.bend + 1; i < p.dirs.size(); ++i) r.push_back(host.step(footfall(i), p.dirs[i]));
  return leg_error(r, t.after + 40 - t.bend, r.size()) / kDeg;
}
}  // namespace

TEST(HdeEliminator, AMagneticHeadingCarriesTheHeadingThroughABend) {
  // Straight-path mode alone carries the drift of the stretch before the bend through it, and
  // the stretch after starts from what that gathered (90 deg/h over the bend's 230 s, partly
  // learnt back: 1.2-3.3 deg left here). The disturbed magnetometer's offset, learnt on the
  // first stretch, tells how far the heading turned in the bend. At the prior's weight (40 deg
  // a reading: the rails' pattern trusted to average out only over hundreds of strides) that
  // leaves 0.4-1.9 deg; weighed as the first stretch measured the pattern (it averages out
  // within its 35 m), 0.3-0.5 deg.
  double sum[3] = {0.0, 0.0, 0.0};
  for (unsigned seed : {1u, 2u, 3u}) {
    const double alone = tunnel_after_bend_error_deg(Magnetometer::none, seed);
    const double prior = tunnel_after_bend_error_deg(Magnetometer::prior, seed);
    const double measured = tunnel_after_bend_error_deg(Magnetometer::measured, seed);
    EXPECT_GT(std::abs(alone), 0.8) << "seed " << seed;
    EXPECT_LT(std::abs(prior), 0.7 * std::abs(alone)) << "seed " << seed << ": " << prior << " against " << alone;
    EXPECT_LT(std::abs(measured), 0.8) << "seed " << seed;
    std::printf("[ figures  ] seed %u: %.2f without, %.2f at the prior weight, %.2f measured\n", seed, alone, prior,
                measured);
    sum[0] += std::abs(alone);
    sum[1] += std::abs(prior);
    sum[2] += std::abs(measured);
  }
  EXPECT_LT(sum[1], 0.6 * sum[0]);
  EXPECT_LT(sum[2], 0.6 * sum[1]);
}

TEST(HdeEliminator, AShadowMeasuresTheDisturbanceItIsActivatedIn) {
  // Activated where a bend begins, the instance has seen no stretch of its own: without more
  // it weighs the disturbed headings at the prior (40 deg a reading) and learns their offset
  // from the bend's first readings, while the drift jumps by 90 deg/h. In shadow it measured
  // the rails' pattern against the host's heading on the 400-m straight before (14 deg a
  // reading, the offset to 1.1 deg) and starts from that: 1.4-1.8 deg left after the bend,
  // against 3.2-4.0 deg. (Active from the start, the same tunnel leaves 0.3-0.4 deg: the
  // stretch before the bend also learnt the drift and the offset together.)
  double sum_measured = 0.0, sum_prior = 0.0;
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    const double measured = shadowed_tunnel_error_deg(true, seed);
    const double prior = shadowed_tunnel_error_deg(false, seed);
    std::printf("[ figures  ] seed %u: %.2f measured in shadow, %.2f at the prior weight\n", seed, measured, prior);
    EXPECT_LT(std::abs(measured), 2.2) << "seed " << seed;
    EXPECT_LT(std::abs(measured), 0.6 * std::abs(prior)) << "seed " << seed;
    sum_measured += std::abs(measured);
    sum_prior += std::abs(prior);
  }
  EXPECT_LT(sum_measured, 0.5 * sum_prior);
}

namespace {
// A walk in along one straight: 60 m outside, where the host's heading is absolute and good
// to 0.4 deg, then 23 m (20 s) past the portal (or the door), where the host coasts on a drift
// it got wrong by 250 deg/h (1.4 deg gained), before the context switches and HDE is seeded
// with that heading; 400 m more of the straight. The PDR drifts 150 deg/h. The walked
// direction's error (deg) over the straight's last 200 m.
double walk_in_error_deg(Mode mode, bool from_last_fix, unsigned seed) {
  auto params = default_params(mode);
  params.run_from_last_fix = from_last_fix;
  HeadingDriftEliminator aid(params);
  aid.set_active(false);
  Pdr pdr(drifting(150.0, seed));
  Path p;
  p.straight(80, 484);
  const std::size_t portal = 46, handover = 64;
  const double clean_variance = (0.4 * kDeg) * (0.4 * kDeg);
  double coast_t = 0.0;
  for (std::size_t i = 0; i < handover; ++i) {
    FootfallInput in = pdr.footfall(p.dirs[i]);
    if (i == portal) coast_t = in.t_s;
    const double host_error = i < portal ? 0.0 : 250.0 * kDeg / 3600.0 * (in.t_s - coast_t);
    in.fused_heading_rad = wrap_two_pi(in.pdr_heading_rad - pdr.heading_error(in.t_s) + host_error);
    in.fused_heading_variance_rad2 =
        clean_variance + (i < portal ? 0.0 : std::pow(80.0 * kDeg / 3600.0 * (in.t_s - coast_t), 2));
    in.fused_absolute = true;
    aid.on_footfall(in);
  }
  FootfallInput in = pdr.footfall(p.dirs[handover]);
  const double host_error = 250.0 * kDeg / 3600.0 * (in.t_s - coast_t);
  Host host(aid);
  host.set_absolute(true);
  host.set_correction(wrap_pi(-pdr.heading_error(in.t_s) + host_error));
  aid.seed(wrap_two_pi(in.pdr_heading_rad + host.correction()),
           clean_variance + std::pow(80.0 * kDeg / 3600.0 * (in.t_s - coast_t), 2));
  aid.set_active(true);
  std::vector<FootfallRecord> r;
  r.push_back(host.step(in, p.dirs[handover]));
  for (std::size_t i = handover + 1; i < p.dirs.size(); ++i) r.push_back(host.step(pdr.footfall(p.dirs[i]), p.dirs[i]));
  return leg_error(r, r.size() - 154, r.size()) / kDeg;
}

// That walk, seeds 1-8: each seed's error carried from the last fix is below worst_deg; the
// mean absolute error seeded at the handover is over min_seeded_deg, and the carried one below
// ratio times it.
void expect_walk_in_from_the_last_fix(Mode mode, double worst_deg, double min_seeded_deg, double ratio) {
  double from_fix = 0.0, seeded = 0.0;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const double fix = std::abs(walk_in_error_deg(mode, true, seed));
    EXPECT_LT(fix, worst_deg) << "seed " << seed;
    from_fix += fix / 8.0;
    seeded += std::abs(walk_in_error_deg(mode, false, seed)) / 8.0;
  }
  std::printf("[ figures  ] %s: %.2f deg on average from the last fix, %.2f seeded at the handover\n",
              mode == Mode::grid ? "the grid after the door" : "after the portal", from_fix, seeded);
  EXPECT_GT(seeded, min_seeded_deg);
  EXPECT_LT(from_fix, ratio * seeded);
}
}  // namespace

TEST(HdeEliminator, AStretchUnderWayAtTheHandoverStartsFromTheLastFix) {
  // Seeded at the handover, the stretch holds what the host gained while it coasted (1.4 deg)
  // as an offset that no stride can see; measured from the host's last clean fix on the same
  // straight, the strides since then tell the drift that made it. Seeds 1-8: 0.15 deg on
  // average against 1.77.
  expect_walk_in_from_the_last_fix(Mode::straight_path, 1.0, 1.0, 0.5);
}

TEST(HdeEliminator, TheLegThatLearnsTheGridAfterADoorStartsFromTheLastFix) {
  // The same walk through a door in grid mode: with the heading absolute, the one long leg
  // makes the grid (first_leg_m), and every later leg is snapped to it, so the grid holds the
  // leg's error for as long as the walker stays. Carried, that leg is fitted from the last fix,
  // but the grid is made at once from the 18 strides since, which cannot tell a 150-deg/h drift
  // (it leaves ~1 deg); from the seed, the host's coasting is in it too. Seeds 1-8: 1.13 deg on
  // average from the last fix, 2.32 from the seed.
  expect_walk_in_from_the_last_fix(Mode::grid, 1.5, 2.0, 0.6);
}

namespace {
// A long corridor, then a gentle bend (a tunnel's, walked in grid mode before the classifier
// calls it a tunnel): 300 m at 80 deg, a 400-m radius bend through 25 deg, 100 m at 105 deg,
// a drift of 150 deg/h either way; the grid configured, the heading absolute. The worst error
// of the walked direction (deg) over 10-stride windows from the bend's start to the end.
double corridor_bend_error_deg(double drift_deg_h, unsigned seed) {
  auto params = default_params();
  params.building_heading_rad = 80.0 * kDeg;
  HeadingDriftEliminator aid(params);
  Host host(aid);
  host.set_absolute(true);
  Pdr pdr(drifting(drift_deg_h, seed));
  const BendTunnel t = bend_tunnel(300, 100, 400, 25);
  const auto r = walk(t.path, pdr, host);
  return worst_window_error_deg(r, t.bend);
}
}  // namespace

TEST(HdeEliminator, ABendAfterALongCorridorIsFoundAgainstTheDriftTheCorridorTaught) {
  // The turn test weighs a run's trend against a drift. Taken where the run began, that is
  // the prior's (0 +- 80 deg/h): a drift that turns the PDR the other way from the bend hides
  // 150 deg/h of it, and the bend's first 45 m are snapped to the corridor. Against the
  // confirmed filter's drift, which the corridor's strides taught, the bend is found after
  // about 30 m whichever way the drift goes. Drifts of +-150 deg/h, seeds 1-4 each: 1.55 deg
  // worst on average (2.18 at worst); against the run's first drift 2.57 (4.63).
  expect_over_drifts_and_seeds(corridor_bend_error_deg, "a bend after a corridor: %.2f deg worst on average, %.2f at worst",
                               1.9, 3.0);
}

namespace {
double value_of(const HdeOutput& o, const std::string& name) {
  for (const auto& [n, v] : o.values)
    if (n == name) return v;
  return std::nan("");
}

// A grid instance (the grid configured at 80 deg) steers a building's corridor; a
// straight-path instance, in shadow, hears its drift (FootfallInput::host_drift, as the
// plugin reads params.drift_from) when `handed_over`; the host hands over to it at
// `handover`. The PDR drifts drift_deg_h. What the host's track walked, stride by stride.
std::vector<FootfallRecord> grid_then_path(const Path& p, std::size_t handover, double drift_deg_h, unsigned seed,
                                           bool handed_over) {
  auto grid_params = default_params();
  grid_params.building_heading_rad = 80.0 * kDeg;
  HeadingDriftEliminator grid(grid_params);
  HeadingDriftEliminator path(default_params(Mode::straight_path));
  path.set_active(false);
  Pdr pdr(drifting(drift_deg_h, seed));
  double correction = 0.0, variance = (0.5 * kDeg) * (0.5 * kDeg);
  std::vector<FootfallRecord> r;
  for (std::size_t i = 0; i < p.dirs.size(); ++i) {
    FootfallInput in = pdr.footfall(p.dirs[i]);
    in.fused_heading_rad = wrap_two_pi(in.pdr_heading_rad + correction);
    in.fused_heading_variance_rad2 = variance;
    in.fused_absolute = true;
    if (i == handover) {
      grid.set_active(false);
      path.seed(in.fused_heading_rad, variance);
      path.set_active(true);
    }
    const HdeOutput g = grid.on_footfall(in);
    if (handed_over && g.has_correction) {
      in.host_drift_rad_s = value_of(g, "drift_deg_h") * kDeg / 3600.0;
      in.host_drift_variance = std::pow(value_of(g, "drift_sigma_deg_h") * kDeg / 3600.0, 2);
    }
    const HdeOutput t = path.on_footfall(in);
    const HdeOutput& steering = i < handover ? g : t;
    if (steering.has_correction) {
      correction = steering.correction_rad;
      variance = steering.variance_rad2;
    }
    FootfallRecord rec;
    rec.true_dir = p.dirs[i];
    rec.fused_walk_dir = std::atan2(in.step_east_m, in.step_north_m) + correction;
    r.push_back(rec);
  }
  return r;
}

// 250 m of corridor, a corner, and then a tunnel that bends at once (a 400-m radius through
// 40 deg, no straight before it to measure a drift on); the handover at the corner. The
// walked direction's error (deg) over the last 10 strides of the bend.
double bend_after_handover_error_deg(double drift_deg_h, unsigned seed, bool handed_over) {
  Path p;
  p.straight(80, 250).corner(80, 170);
  const std::size_t handover = p.dirs.size();
  p.arc(170, 400, 40);
  const auto r = grid_then_path(p, handover, drift_deg_h, seed, handed_over);
  return leg_error(r, r.size() - 10, r.size()) / kDeg;
}

// A tunnel walked in grid mode until the classifier says so (config/auto.yaml): 300 m of
// straight, a 400-m bend through 25 deg that the grid instance finds and lets go, the
// handover 35 m into it, 130 m more of the bend and the straight after it. The worst error
// of the walked direction (deg) over 10-stride windows from the handover on.
double handover_in_a_bend_error_deg(double drift_deg_h, unsigned seed) {
  const BendTunnel t = bend_tunnel(300, 100, 400, 25);
  const std::size_t handover = t.bend + static_cast<std::size_t>(35.0 / Path::kStride);
  const auto r = grid_then_path(t.path, handover, drift_deg_h, seed, true);
  return worst_window_error_deg(r, handover);
}
}  // namespace

TEST(HdeEliminator, TheDriftOneInstanceLearntIsHandedToTheNext) {
  // The seed carries the heading and its variance, not the drift the corridor's legs taught
  // the grid instance; a tunnel that bends from its portal has no straight to learn it on,
  // so the heading drifts through the bend at the whole residual rate. Heard in shadow
  // (params.drift_from), the drift comes with the heading. Drifts of +-150 deg/h, seeds 1-4
  // each, the error at the end of the bend: 0.59 deg on average (1.55 at worst); seeded
  // alone, 9.84 on average.
  const Spread e = over_drifts_and_seeds([](double d, unsigned s) { return bend_after_handover_error_deg(d, s, true); });
  const Spread alone =
      over_drifts_and_seeds([](double d, unsigned s) { return bend_after_handover_error_deg(d, s, false); });
  std::printf("[ figures  ] the bend after the handover: %.2f deg on average, %.2f at worst; seeded alone %.2f\n",
              e.mean, e.worst, alone.mean);
  EXPECT_LT(e.worst, 2.0);
  EXPECT_GT(alone.mean, 3.0);
}

TEST(HdeEliminator, AHandoverInABendTakesTheHeadingOfTheInstanceThatSteered) {
  // A grid instance snapping the start of a bend it has not found yet keeps its variance
  // level, so a straight-path shadow took its anchor there, in the bend, with the grid's
  // heading pulled back by the snaps; at the handover the run was still the anchor's, and the
  // bend's first 35 m were carried in as a straight stretch (tunnel-turn-in seed 6: 2.7 deg
  // at once). An instance that says its drift (drift_from) hands over its heading and drift
  // at the seed instead: no anchor while one steers. Drifts of +-150 deg/h, seeds 1-4 each:
  // 1.26 deg worst on average, 1.96 at worst; anchored there, 3.18 and 4.03.
  expect_over_drifts_and_seeds(handover_in_a_bend_error_deg,
                               "a handover in a bend: %.2f deg worst on average, %.2f at worst", 2.0, 2.6);
}

namespace {
// A straight-path instance in shadow behind a host whose heading is right to 0.5 deg and
// which says the drift it corrects (as a drift_from instance does) to 20 deg/h: 300 m of
// straight, then a 400-m bend through 25 deg. How far into the bend (m) the shadow's run
// ends; the bend's length if it never does.
double shadow_bend_found_after_m(double drift_deg_h, unsigned seed) {
  HeadingDriftEliminator aid(default_params(Mode::straight_path));
  aid.set_active(false);
  Pdr pdr(drifting(drift_deg_h, seed));
  const BendTunnel t = bend_tunnel(300, 100, 400, 25);
  std::size_t last_strides = 0;
  for (std::size_t i = 0; i < t.after; ++i) {
    FootfallInput in = pdr.footfall(t.path.dirs[i]);
    in.fused_heading_rad = wrap_two_pi(in.pdr_heading_rad - pdr.heading_error(in.t_s));
    in.fused_heading_variance_rad2 = (0.5 * kDeg) * (0.5 * kDeg);
    in.fused_absolute = true;
    in.host_drift_rad_s = -drift_deg_h * kDeg / 3600.0;  // d = dc/dt, c = minus the PDR's error
    in.host_drift_variance = std::pow(20.0 * kDeg / 3600.0, 2);
    const auto strides = static_cast<std::size_t>(value_of(aid.on_footfall(in), "leg_strides"));
    if (i > t.bend && strides < last_strides) return static_cast<double>(i - t.bend) * Path::kStride;
    last_strides = strides;
  }
  return static_cast<double>(t.after - t.bend) * Path::kStride;
}
}  // namespace

TEST(HdeEliminator, AShadowsRunEndsWhereTheBendBegins) {
  // In shadow the turn test kept the drift of the run's first stride: at a door, the prior's
  // 0 +- 80 deg/h, so a drift of 150 deg/h turning the PDR against a bend hid it, and the
  // run that a handover carries (run_from_last_fix) went on into the bend. Against the drift
  // the shadow follows, as while active against the confirmed filter's, the run ends 27 m
  // into the bend on average (30 at worst), whichever way the drift goes; against the run's
  // first drift 35 m with the drift and 65 m against it. Drifts of +-150 deg/h, seeds 1-4 each.
  expect_over_drifts_and_seeds(shadow_bend_found_after_m, "a bend in shadow: found %.0f m in on average, %.0f at worst",
                               35.0, 45.0);
}

TEST(HdeEliminator, ShadowFollowsTheHostAndActivationDoesNotJump) {
  HeadingDriftEliminator aid(default_params());
  aid.set_active(false);
  Host host(aid);
  host.set_correction(12.0 * kDeg);  // another aid has steered the heading
  Pdr pdr(WalkErrors{});
  Path p = rectangle_laps(0.0, 1);
  std::size_t i = 0;
  for (; i < 40; ++i) {
    const FootfallRecord r = host.step(pdr.footfall(p.dirs[i]), p.dirs[i]);
    EXPECT_FALSE(r.out.has_correction);
    EXPECT_EQ(r.out.state, HdeState::shadow);
    EXPECT_NEAR(aid.filter().correction_rad() / kDeg, 12.0, 1e-9);
  }
  // The host hands over: seed, then active; the first output keeps the fused heading.
  pdrnav::hde::FootfallInput in = pdr.footfall(p.dirs[i]);
  const double fused_before = wrap_two_pi(in.pdr_heading_rad + host.correction());
  aid.seed(fused_before, (1.0 * kDeg) * (1.0 * kDeg));
  aid.set_active(true);
  for (; i < p.dirs.size(); ++i) {
    const FootfallRecord r = host.step(i == 40 ? in : pdr.footfall(p.dirs[i]), p.dirs[i]);
    if (r.out.has_correction) {
      // Before the grid is learned the host's correction stands; afterwards it starts there.
      EXPECT_NEAR(wrap_pi(r.out.correction_rad - 12.0 * kDeg) / kDeg, 0.0, 1.0) << i;
      break;
    }
  }
  EXPECT_LT(i, p.dirs.size());
}

TEST(HdeEliminator, RestCorrectionKeepsTheFusedHeading) {
  HeadingDriftEliminator aid(default_params());
  Host host(aid);
  WalkErrors e;
  e.stride_noise_deg = 0.0;
  Pdr pdr(e);
  Path p = rectangle_laps(0.0, 1);
  p.straight(0, 10);
  FootfallRecord last;
  for (double d : p.dirs) last = host.step(pdr.footfall(d), d);
  ASSERT_TRUE(aid.grid().known());
  ASSERT_EQ(last.out.state, HdeState::snapping);
  const double before = wrap_two_pi(last.pdr_heading + last.correction);
  // The walker stood 20 s; the PDR's zero angular rate update turned its heading by -3 deg.
  pdr.rest_correction(-3.0 * kDeg);
  pdrnav::hde::FootfallInput in = pdr.footfall(0.0, Path::kStride, 21.0);
  in.rest_heading_correction_rad = -3.0 * kDeg;
  in.rest = true;
  const FootfallRecord r = host.step(in, 0.0);
  ASSERT_TRUE(r.out.has_correction);
  const double after = wrap_two_pi(in.pdr_heading_rad + r.out.correction_rad);
  // The fused heading does not jump (the drift rate moves it by < 0.05 deg in 21 s).
  EXPECT_NEAR(wrap_pi(after - before) / kDeg, 0.0, 0.05);
  EXPECT_NEAR(wrap_pi(r.out.correction_rad - last.correction) / kDeg, 3.0, 0.05);
}

// The grid is learned with a PDR that does not drift; at a first stand nothing changes. Then
// the gyro bias wanders (the PDR drifts at 100 deg/h) on a walk with no straight legs (loops
// and S-curves), where HDE measures nothing. At a second stand the PDR's rest update finds
// the bias and stops drifting. The bookkeeping alone (the residual falls by what the PDR's
// estimate rose) turned the drift HDE never saw into one applied the other way; the rest's
// measurement (the PDR's own bias variance, ABI 1.4) keeps the heading after the stand.
TEST(HdeEliminator, ARestTellsTheDriftWhereNoLegDid) {
  auto growth_after_rest = [](bool rest_update) {
    HdeParams params = default_params();
    params.rest_drift_update = rest_update;
    HeadingDriftEliminator aid(params);
    Host host(aid);
    WalkErrors e;
    Pdr pdr(e);
    walk(rectangle_laps(0.0, 2), pdr, host);
    EXPECT_TRUE(aid.grid().known());
    auto stand = [&] {
      pdrnav::hde::FootfallInput in = pdr.footfall(0.0, Path::kStride, 20.0);
      in.rest = true;
      return host.step(in, 0.0);
    };
    pdr.rest_rebias(0.0, 5.0);
    stand();
    pdr.wander(100.0);
    Path curvy;
    for (int k = 0; k < 3; ++k) curvy.arc(0, 2.5, 360).arc(0, 2.5, -360);
    for (int i = 0; i < 60; ++i) curvy.dirs.push_back(25.0 * kDeg * std::sin(2.0 * std::numbers::pi * i / 12.0));
    const std::uint64_t used = aid.statistics().strides_used;
    walk(curvy, pdr, host);
    EXPECT_EQ(aid.statistics().strides_used, used);  // nothing measured the wander
    pdr.rest_rebias(0.0, 5.0);
    const FootfallRecord at_rest = stand();
    const double error_at_rest = wrap_pi(pdr.heading_error(at_rest.t) + at_rest.correction);
    const FootfallRecord last = walk(curvy, pdr, host).back();
    return std::abs(wrap_pi(pdr.heading_error(last.t) + last.correction - error_at_rest)) / kDeg;
  };
  const double with = growth_after_rest(true), without = growth_after_rest(false);
  std::printf("[ figures  ] heading error gained on a curvy walk after a stand: %.2f deg with the rest's measurement, "
              "%.2f deg without\n",
              with, without);
  EXPECT_LT(with, 1.0);
  EXPECT_GT(without, 3.0);
}

TEST(HdeEliminator, AnotherAidSteeringTheHostIsFollowed) {
  // HDE active but not the only aid: when the host's fused heading is not what HDE's last
  // correction made it, someone else steered; HDE takes that heading over instead of pulling
  // the track back.
  HeadingDriftEliminator aid(default_params());
  Host host(aid);
  Pdr pdr(WalkErrors{});
  Path p = rectangle_laps(0.0, 1);
  std::size_t i = 0;
  for (; i < 60; ++i) host.step(pdr.footfall(p.dirs[i]), p.dirs[i]);
  ASSERT_TRUE(aid.grid().known());
  const double steered = host.correction() + 2.0 * kDeg;  // say, an absolute aid spoke
  host.set_correction(steered);
  const FootfallRecord r = host.step(pdr.footfall(p.dirs[i]), p.dirs[i]);
  EXPECT_EQ(aid.statistics().overridden, 1u);
  ASSERT_TRUE(r.out.has_correction);
  EXPECT_NEAR(wrap_pi(r.out.correction_rad - steered) / kDeg, 0.0, 0.01);
  // ...and goes on from there: the next footfalls are not pulled back by 2 deg.
  const FootfallRecord r2 = host.step(pdr.footfall(p.dirs[i + 1]), p.dirs[i + 1]);
  EXPECT_NEAR(wrap_pi(r2.out.correction_rad - steered) / kDeg, 0.0, 0.05);
  EXPECT_EQ(aid.statistics().overridden, 1u);
}
