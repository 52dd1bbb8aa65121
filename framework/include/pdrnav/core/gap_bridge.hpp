#pragma once
// Bridges a gap in the samples (a radio dropout, a logger that missed a buffer) with the
// walker's last stride. A walking foot repeats its motion from stride to stride, so the best
// guess of the lost samples is the last stride's, played on from where the gap began. The INS
// then carries the foot through a swing like the last one, and the next stance's updates
// correct what differed. Integrating over the gap in one step instead loses the foot's
// rotation in it: a 0.1-s gap in a swing is tens of degrees of pitch, and the heading error
// that leaves spoils the rest of the walk (docs/accuracy.md, "Gaps in the samples").
//
// The template is one cycle of the samples before the gap, [t0 - P, t0], with P the shift
// near the stride period at which the last half period before the gap repeats best (so the
// cycle joins the gap's start smoothly). Cadence drifts, so the cycle's phase where the
// samples resume is matched too (against the first samples after the gap), and the cycle is
// played at the constant rate that lands there: within kMaxStretch of real time.
//
// After a corner a stride from before it is repeated (the walker mostly goes straight on). A
// foot that stood when the gap began, with no stride period (a walker who stands), is held at
// the mean of its last samples. A gap longer than max_bridge_s or (walking) than a stride, or
// one while walking before the period is known, is not bridged. Bridged samples are copies,
// not measurements: the core's rest update does not learn from them.
#include <cstddef>
#include <vector>

#include "pdrnav/core/imu_sample.hpp"

namespace pdrnav {

class GapBridge {
 public:
  // The stride period is the median of the last intervals between footfalls, used while the
  // newest footfall is at most this many periods old (the walker is still walking).
  static constexpr double kWalkingPeriods = 1.5;
  // Periods a walker's stride can take, s: shorter or longer intervals are not a stride.
  static constexpr double kMinPeriodS = 0.4, kMaxPeriodS = 2.5;
  // The cycle P is searched within this fraction of the period: consecutive strides differ
  // in duration by a few percent, at a turn or a change of pace by up to ~20 %.
  static constexpr double kPeriodSearch = 0.2;
  // Samples compared after the gap, s: a heel strike or a toe-off and what follows. (Before
  // it, half a stride period is compared: there are samples enough.)
  static constexpr double kMatchS = 0.1;
  // The cycle is played at most this much faster or slower than real time.
  static constexpr double kMaxStretch = 0.2;
  // A gap while walking is bridged up to this many cycles: the template is one stride, and
  // beyond it what the walker did differently outweighs what it repeats (LORD walks: gaps of
  // one stride bridged are better on 7 of 7 walks, of 1.2 strides on 1 of 4; docs/accuracy.md).
  static constexpr double kMaxCycles = 1.0;
  // Cycles whose turns differ by more than this are a corner's (two straight strides, or two
  // on a circle, differ by a few degrees): repeating the corner would turn the track as much
  // again, so the one of the last kCandidateCycles that turned least is repeated.
  static constexpr double kMaxTurnChangeRad = 15.0 * 3.14159265358979323846 / 180.0;
  static constexpr int kCandidateCycles = 3;
  // A standing foot is held at the mean of its samples over this long before the gap.
  static constexpr double kHoldMeanS = 0.25;

  // Bounds on the work and memory of a bridge at any rate: the ring's length, the samples
  // compared (spread evenly over the windows) and the steps of each search (1 ms at a
  // 1-s stride; finer than a sample below 500 Hz).
  static constexpr std::size_t kMaxRing = std::size_t{1} << 15;
  static constexpr std::size_t kMaxCompared = 128;
  static constexpr double kMaxSteps = 1000.0;

  // nominal_dt: the filled samples' spacing.
  void reset(double nominal_dt, double max_bridge_s);
  // Every real sample the core navigates, in time order (navigation time).
  void remember(const ImuSample& s);
  void note_footfall(double t);
  // The number of real samples after the gap that fill() would like to see (kMatchS).
  std::size_t samples_to_match() const;
  // The samples to navigate between the last remembered sample and after.front() (the first
  // sample after the gap), appended to out: at the nominal spacing, no magnetometer. after:
  // the samples from the gap's end on, as many as there are up to samples_to_match(). foot_still:
  // the foot stood at the gap's start. Returns false (nothing appended) when not bridged.
  bool fill(const std::vector<ImuSample>& after, bool foot_still, std::vector<ImuSample>& out) const;
  // Time of the last remembered sample (where a gap starts), 0 if none.
  double last_t() const { return size_ ? ring(size_ - 1).t : 0.0; }
  // The stride period in use at the last remembered sample, 0 if none.
  double stride_period() const;

 private:
  ImuSample at(double t) const;  // linear interpolation in the ring (t within it)
  const ImuSample& ring(std::size_t i) const { return ring_[(head_ + i) % ring_.size()]; }
  // The turn (rad, about the cycle's mean vertical) of the cycle [t_end - p, t_end].
  double cycle_turn(double t_end, double p) const;
  // The shift P near period at which the samples before the gap repeat best.
  double best_cycle(double period) const;
  // The sample of the cycle [t0 - p, t0] at phase psi (any real; taken modulo p).
  ImuSample cycle(double t0, double p, double psi) const;

  double dt_ = 0.0;
  double max_bridge_s_ = 0.0;
  std::vector<ImuSample> ring_;
  std::size_t head_ = 0, size_ = 0;  // oldest sample, count
  double footfall_t_[4] = {0, 0, 0, 0};
  std::size_t footfalls_ = 0;
};

}  // namespace pdrnav
