#include "pdrnav/sim/walk_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pdrnav/common/error.hpp"
#include "pdrnav/geo/igrf_model.hpp"

namespace pdrnav::sim {

namespace {

constexpr double kG = 9.80665;

Scenario with_options(Scenario sc, const SimulationOptions& o) {
  if (o.rate_hz) sc.rate_hz = *o.rate_hz;
  if (!(sc.rate_hz >= 60.0 && sc.rate_hz <= 1000.0))
    throw ConfigError("rate " + std::to_string(sc.rate_hz) + " Hz out of range: must be 60 to 1000");
  if (o.sampling) sc.imu.sampling = *o.sampling;
  if (o.dropouts_per_minute) {
    if (!(*o.dropouts_per_minute >= 0.0 && *o.dropouts_per_minute <= 600.0))
      throw ConfigError("dropouts per minute out of range: must be 0 to 600");
    sc.imu.dropouts.per_minute = *o.dropouts_per_minute;
  }
  if (o.ideal) {
    sc.imu.enabled = false;
    sc.magnetometer.enabled = false;
  }
  return sc;
}

geo::MagneticField site_field(const Scenario& sc, const SimulationOptions& o) {
  const auto model = geo::IgrfModel::load(geo::locate_igrf_coefficients(o.igrf_coefficients));
  return model.field_geodetic(sc.site.latitude_deg, sc.site.longitude_deg, sc.site.altitude_m,
                              geo::decimal_year_from_iso_date(sc.site.date));
}

}  // namespace

WalkSimulator::WalkSimulator(Scenario scenario, const SimulationOptions& o)
    : scenario_(with_options(std::move(scenario), o)),
      seed_(o.seed.value_or(scenario_.seed)),
      rate_(scenario_.rate_hz),
      year_(geo::decimal_year_from_iso_date(scenario_.site.date)),
      trajectory_(FootstepPlanner::plan(scenario_), scenario_.gait),
      environment_(scenario_, trajectory_.footsteps(), site_field(scenario_, o)),
      imu_(scenario_.imu, rate_, seed_),
      mag_(scenario_.magnetometer, seed_),
      dropout_random_(seed_ ^ 0xd1b54a32d192ed03ULL) {
  count_ = static_cast<std::uint64_t>(std::floor(trajectory_.duration() * rate_)) + 1;
  next_dropout(0.0);
}

void WalkSimulator::next_dropout(double after_t) {
  const DropoutParameters& d = scenario_.imu.dropouts;
  if (d.per_minute <= 0) return;
  // Exponential waiting time and length (inverse CDF of uniforms in (0, 1]).
  const double wait = -std::log(1.0 - dropout_random_.uniform()) * 60.0 / d.per_minute;
  const double length = std::clamp(-std::log(1.0 - dropout_random_.uniform()) * d.mean_s, 1.0 / rate_, d.max_s);
  next_drop_ = Dropout{after_t + wait, after_t + wait + length};
}

bool WalkSimulator::next(SimSample& s) {
  if (i_ >= count_) return false;
  const double t = static_cast<double>(i_++) / rate_;  // no accumulated rounding
  s.truth = trajectory_.evaluate(t);
  const FootState& f = s.truth;
  s.ideal.t = s.measured.t = t;
  if (scenario_.imu.sampling == ImuSampling::average) {
    // The mean over [t - dt/2, t + dt/2] by the midpoint rule; 16 points sample the heel
    // strike's 40 Hz burst at 960 Hz and more at every rate.
    constexpr int kPoints = 16;
    s.ideal.gyro.setZero();
    s.ideal.accel.setZero();
    for (int k = 0; k < kPoints; ++k) {
      const double tk = t + ((k + 0.5) / kPoints - 0.5) / rate_;
      const FootState fk = trajectory_.evaluate(std::clamp(tk, 0.0, trajectory_.duration()));
      s.ideal.gyro += fk.omega_b / kPoints;
      s.ideal.accel += fk.r_nb.transpose() * (fk.a + Eigen::Vector3d(0.0, 0.0, kG)) / kPoints;
    }
  } else {
    s.ideal.gyro = f.omega_b;
    s.ideal.accel = f.r_nb.transpose() * (f.a + Eigen::Vector3d(0.0, 0.0, kG));  // f = R^T (a - g)
  }
  s.ideal.mag = f.r_nb.transpose() * environment_.field_uT(f.p);
  s.ideal.has_mag = s.measured.has_mag = true;
  imu_.apply(s.ideal.gyro, s.ideal.accel, s.measured.gyro, s.measured.accel);
  s.measured.mag = mag_.apply(s.ideal.mag);
  double h = 90.0 - f.yaw * 180.0 / std::numbers::pi;
  h = std::fmod(h, 360.0);
  if (h < 0) h += 360.0;
  s.heading_deg = h >= 360.0 ? 0.0 : h;
  s.dropped = false;
  if (next_drop_.t_end > 0 && t >= next_drop_.t_start) {
    if (t < next_drop_.t_end) {
      s.dropped = true;
      if (dropouts_.empty() || dropouts_.back().t_start != next_drop_.t_start) dropouts_.push_back(next_drop_);
    } else {
      next_dropout(t);
    }
  }
  return true;
}

}  // namespace pdrnav::sim
