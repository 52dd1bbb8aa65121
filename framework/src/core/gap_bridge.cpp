#include "pdrnav/core/gap_bridge.hpp"


#include <algorithm>
#include <cmath>
#include <limits>


namespace pdrnav {

namespace {
// Distance of two samples' motion: rates in rad/s, specific force in g (a swing's rates reach
// 5-10 rad/s, a heel strike's specific force a few g: both matter).
double mismatch(const ImuSample& a, const ImuSample& b) {
  constexpr double kInvG = 1.0 / 9.80665;
  return (a.gyro - b.gyro).squaredNorm() + ((a.accel - b.accel) * kInvG).squaredNorm();
}
}  // namespace

void GapBridge::reset(double nominal_dt, double max_bridge_s) {
  dt_ = nominal_dt;
  max_bridge_s_ = max_bridge_s;
  // The candidate cycles at the longest period searched, the half period compared before
  // them, and a margin.
  const double span = (kCandidateCycles + 0.5) * (1.0 + kPeriodSearch) * kMaxPeriodS + 0.1;
  // Capped, so a log at tens of kHz (or a clock that says so) cannot claim memory: a ring
  // too short for a period does not bridge.
  ring_.assign(dt_ > 0 ? std::min<std::size_t>(static_cast<std::size_t>(std::ceil(span / dt_)) + 4, kMaxRing) : 0,
               ImuSample{});
  head_ = size_ = 0;
  footfalls_ = 0;
}

void GapBridge::remember(const ImuSample& s) {
  if (ring_.empty()) return;
  if (size_ < ring_.size()) {
    ring_[(head_ + size_++) % ring_.size()] = s;
  } else {
    ring_[head_] = s;
    head_ = (head_ + 1) % ring_.size();
  }
}

void GapBridge::note_footfall(double t) {
  std::rotate(footfall_t_, footfall_t_ + 1, footfall_t_ + 4);
  footfall_t_[3] = t;
  footfalls_ = std::min<std::size_t>(footfalls_ + 1, 4);
}

std::size_t GapBridge::samples_to_match() const {
  return dt_ > 0 ? static_cast<std::size_t>(std::lround(kMatchS / dt_)) + 1 : 1;
}

double GapBridge::stride_period() const {
  if (footfalls_ < 2 || size_ == 0) return 0.0;
  // The median of the last (up to) three intervals that are strides.
  double d[3] = {0, 0, 0};
  int n = 0;
  for (std::size_t i = 4 - footfalls_ + 1; i < 4; ++i) {
    const double p = footfall_t_[i] - footfall_t_[i - 1];
    if (p >= kMinPeriodS && p <= kMaxPeriodS && n < 3) d[n++] = p;
  }
  if (n == 0) return 0.0;
  const double period = n == 1   ? d[0]
                        : n == 2 ? 0.5 * (d[0] + d[1])
                                 : std::max(std::min(d[0], d[1]), std::min(std::max(d[0], d[1]), d[2]));
  // A walker whose last footfall is older than this has stopped or slowed: no period.
  return ring(size_ - 1).t - footfall_t_[3] <= kWalkingPeriods * period ? period : 0.0;
}

ImuSample GapBridge::at(double t) const {
  // Binary search over the ring's logical order (times increase).
  std::size_t lo = 0, hi = size_ - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (ring(mid).t <= t ? lo : hi) = mid;
  }
  const ImuSample& a = ring(lo);
  const ImuSample& b = ring(hi);
  const double span = b.t - a.t;
  const double w = span > 0 ? std::clamp((t - a.t) / span, 0.0, 1.0) : 0.0;
  ImuSample s;
  s.gyro = (1 - w) * a.gyro + w * b.gyro;
  s.accel = (1 - w) * a.accel + w * b.accel;
  return s;
}

ImuSample GapBridge::cycle(double t0, double p, double psi) const {
  const double phase = psi - p * std::floor(psi / p);  // [0, p)
  return at(t0 - p + phase);
}

double GapBridge::cycle_turn(double t_end, double p) const {
  // The rate about the cycle's mean specific force (the vertical of the foot's mean
  // attitude, the stance's), integrated: the turn the stride made. The swing's pitch and
  // roll, about nearly horizontal axes, add little; a cycle that starts a few samples off
  // its phase is not taken for a turn, as its net rotation would be.
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < size_; ++i)
    if (ring(i).t > t_end - p && ring(i).t <= t_end) f += ring(i).accel;
  if (f.squaredNorm() == 0.0) return 0.0;
  const Eigen::Vector3d up = f.normalized();
  double turn = 0.0;
  for (std::size_t i = 1; i < size_; ++i) {
    const ImuSample& a = ring(i - 1);
    const ImuSample& b = ring(i);
    if (b.t <= t_end - p || b.t > t_end) continue;
    turn += 0.5 * (a.gyro + b.gyro).dot(up) * (b.t - a.t);
  }
  return turn;
}

double GapBridge::best_cycle(double period) const {
  // Compared over the last half period before the gap: it holds a swing or a stance's end,
  // not only a stance, where every shift fits. Searched outward from the period, so among
  // shifts that fit equally the nearest wins.
  const double t0 = last_t();
  const double oldest = ring(0).t;
  const auto k = static_cast<std::size_t>(0.5 * period / dt_);
  const std::size_t every = std::max<std::size_t>(1, k / kMaxCompared);
  const double step = std::max(dt_, period / kMaxSteps);
  const auto steps = static_cast<int>(kPeriodSearch * period / step);
  const auto error = [&](double p) {
    double e = 0.0;
    for (std::size_t i = 0; i < k && i < size_; i += every) {
      const ImuSample& s = ring(size_ - 1 - i);
      e += mismatch(s, at(s.t - p));
    }
    return e;
  };
  double best = period, best_e = error(period);
  for (int j = 1; j <= steps; ++j) {
    for (const double p : {period + j * step, period - j * step}) {
      if (t0 - p - static_cast<double>(k) * dt_ < oldest) continue;
      const double e = error(p);
      if (e < best_e) best_e = e, best = p;
    }
  }
  return best;
}

bool GapBridge::fill(const std::vector<ImuSample>& after, bool foot_still, std::vector<ImuSample>& out) const {
  if (size_ < 2 || dt_ <= 0 || after.empty()) return false;
  const ImuSample& last = ring(size_ - 1);
  const double t0 = last.t, t1 = after.front().t;
  const double gap = t1 - t0;
  if (gap <= 0 || gap > max_bridge_s_) return false;
  const double period = stride_period();
  if (period <= 0 && !foot_still) return false;
  if (period > 0 && t0 - 1.5 * period < ring(0).t) return false;  // too little kept to compare

  double p = 0.0, rate = 1.0, template_end = t0;
  if (period > 0) {
    p = best_cycle(period);
    if (gap > kMaxCycles * p) return false;
    // Which stride to repeat: the last, unless the last strides turned unlike each other (a
    // corner, whose turn may straddle two cycles; then the walker mostly goes straight on):
    // then the one of the last three cycles that turned least. On a circle they agree and
    // the last is repeated, turn and all.
    double turns[kCandidateCycles];
    int n = 0;
    while (n < kCandidateCycles && t0 - (n + 1) * p - 0.5 * period >= ring(0).t) {
      turns[n] = cycle_turn(t0 - n * p, p);
      ++n;
    }
    bool alike = true;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) alike &= std::abs(turns[i] - turns[j]) <= kMaxTurnChangeRad;
    if (!alike) {
      int least = 0;
      for (int i = 1; i < n; ++i)
        if (std::abs(turns[i]) < std::abs(turns[least])) least = i;
      template_end = t0 - least * p;
    }
    // The phase at which the samples after the gap fit the cycle best, and the rate that
    // reaches it from phase 0 at t0 (the phase the cycle joins the gap's start at).
    // Searched outward from the phase real time would reach: in a stance every phase of the
    // stance fits, and then the cadence is taken as unchanged.
    const double psi_real = gap - p * std::floor(gap / p);
    const std::size_t every = std::max<std::size_t>(1, after.size() / kMaxCompared);
    const auto error = [&](double psi) {
      double e = 0.0;
      for (std::size_t i = 0; i < after.size(); i += every)
        e += mismatch(after[i], cycle(template_end, p, psi + (after[i].t - t1)));
      return e;
    };
    double best_psi = psi_real, best_e = error(psi_real);
    const double step = std::max(dt_, p / kMaxSteps);
    const auto steps = static_cast<int>(0.5 * p / step);
    for (int j = 1; j <= steps; ++j) {
      for (const double psi : {psi_real + j * step, psi_real - j * step}) {
        const double e = error(psi);
        if (e < best_e) best_e = e, best_psi = psi;
      }
    }
    const double shift = best_psi - psi_real;  // within [-p/2, p/2]
    rate = std::clamp((gap + shift) / gap, 1.0 - kMaxStretch, 1.0 + kMaxStretch);
  }
  // A foot that stands is held at the mean of its last samples: one sample repeated would
  // integrate its noise coherently (a gyro's 1 deg/s of white noise per sample, 1 deg a second).
  ImuSample still = last;
  if (period <= 0) {
    still.gyro.setZero();
    still.accel.setZero();
    std::size_t n = 0;
    for (std::size_t i = size_; i-- > 0 && ring(i).t > t0 - kHoldMeanS;) {
      still.gyro += ring(i).gyro;
      still.accel += ring(i).accel;
      ++n;
    }
    still.gyro /= static_cast<double>(n);
    still.accel /= static_cast<double>(n);
  }
  // Samples at t0 + k dt up to half a step before t1: the real sample follows at >= dt / 2.
  const auto n = static_cast<std::size_t>(std::max(0.0, std::floor(gap / dt_ - 0.5)));
  for (std::size_t k = 1; k <= n; ++k) {
    const double t = t0 + static_cast<double>(k) * dt_;
    ImuSample s = period > 0 ? cycle(template_end, p, rate * (t - t0)) : still;
    s.t = t;
    s.mag.setZero();
    s.has_mag = false;
    out.push_back(s);
  }
  return true;
}

}  // namespace pdrnav
