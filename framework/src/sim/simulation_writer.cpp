#include "pdrnav/sim/simulation_writer.hpp"

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numbers>

#include "pdrnav/common/error.hpp"
#include "pdrnav/common/json_provenance.hpp"
#include "pdrnav/common/json_writer.hpp"
#include "pdrnav/io/imu_csv_writer.hpp"

namespace pdrnav::sim {

namespace {

class File {
 public:
  explicit File(const std::string& path) : path_(path), f_(std::fopen(path.c_str(), "w")) {
    if (!f_) throw InputError(path, 0, std::string("cannot write: ") + std::strerror(errno));
  }
  ~File() {
    if (f_) std::fclose(f_);
  }
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  std::FILE* get() { return f_; }
  void close() {
    std::FILE* f = f_;
    f_ = nullptr;
    if (std::fclose(f) != 0) throw InputError(path_, 0, std::string("write failed: ") + std::strerror(errno));
  }

 private:
  std::string path_;
  std::FILE* f_;
};

// What the anomalies do to the field at p: |B - B_earth| (uT) and the turn of the horizontal
// field (deg, [0, 180]); the truth for judging a disturbance detector at each footfall.
struct AnomalyTruth {
  double uT = 0.0;
  double heading_deg = 0.0;
};

AnomalyTruth anomaly_at(const MagneticEnvironment& env, const Eigen::Vector3d& p) {
  const Eigen::Vector3d b = env.field_uT(p);
  const Eigen::Vector3d& e = env.earth_uT();
  const double cross = e.x() * b.y() - e.y() * b.x();
  const double dot = e.x() * b.x() + e.y() * b.y();
  // abs: a -0 cross product would print "-0.0000" where there is no anomaly.
  return {(b - e).norm(), std::abs(std::atan2(cross, dot)) * 180.0 / std::numbers::pi};
}

double compass_deg(double yaw) {
  double h = std::fmod(90.0 - yaw * 180.0 / std::numbers::pi, 360.0);
  if (h < 0) h += 360.0;
  return h >= 360.0 ? 0.0 : h;
}

void vec(JsonWriter& w, const char* key, const Eigen::Vector3d& v) {
  w.key(key).begin_array().value(v.x()).value(v.y()).value(v.z()).end_array();
}

void mat(JsonWriter& w, const char* key, const Eigen::Matrix3d& m) {
  w.key(key).begin_array();
  for (int i = 0; i < 3; ++i) w.begin_array().value(m(i, 0)).value(m(i, 1)).value(m(i, 2)).end_array();
  w.end_array();
}

void triad(JsonWriter& w, const char* key, const ImuErrorModel::Triad& t, bool gyro) {
  const char* u = gyro ? "rad_s" : "mps2";
  const std::string s = u;
  w.key(key).begin_object();
  w.field("noise_density_" + s + "_sqrt_hz", t.spec.noise_density);
  vec(w, ("turn_on_bias_" + s).c_str(), t.turn_on_bias);
  // The Gauss-Markov state at t = 0 and, since this is written after the walk, the whole bias
  // at its last sample: a bias estimate is scored against the bias of its own time.
  vec(w, ("initial_instability_" + s).c_str(), t.initial_instability);
  vec(w, ("final_bias_" + s).c_str(), t.bias());
  w.field("bias_instability_sigma_" + s, t.spec.bias_instability_sigma);
  w.field("bias_correlation_s", t.spec.bias_correlation_s);
  w.field("bias_random_walk_" + s + "_sqrt_s", t.spec.bias_random_walk);
  mat(w, "gain", t.gain);  // measured = gain * true + bias + noise
  w.field("range_" + s, t.spec.range).field("lsb_" + s, t.spec.lsb);
  w.field("saturated_samples", t.saturated);
  w.end_object();
}

}  // namespace

std::string SimulationWriter::meta_json(const WalkSimulator& sim, const SimulationSummary& sum) {
  const Scenario& sc = sim.scenario();
  JsonWriter w;
  w.begin_object();
  write_json_provenance(w);
  w.field("format", "pdrnav-sim-1").field("scenario", sc.name).field("scenario_file", sc.file);
  w.field("seed", sim.seed()).field("rate_hz", sim.rate_hz()).field("samples", sum.samples);
  w.field("duration_s", sum.duration_s).field("footfalls", sum.footfalls).field("distance_m", sum.distance_m);
  w.field("climb_m", sum.climb_m).field("gravity_mps2", 9.80665);
  geo::write_site_json(w, &sc.site);
  w.field("decimal_year", sim.decimal_year());
  const auto& f = sim.environment().igrf();
  w.key("igrf").begin_object().field("model", "IGRF-14");
  w.field("north_nT", f.north_nT).field("east_nT", f.east_nT).field("down_nT", f.down_nT);
  w.field("horizontal_nT", f.horizontal_nT).field("total_nT", f.total_nT);
  w.field("declination_deg", f.declination_deg).field("inclination_deg", f.inclination_deg);
  vec(w, "enu_uT", sim.environment().earth_uT());
  w.field("total_uT", f.total_nT / 1000.0).end_object();
  w.key("imu").begin_object().field("errors", sim.imu_errors().enabled());
  w.field("sampling", imu_sampling_name(sim.scenario().imu.sampling));
  // Only when on, so the meta.json of scenarios without them keeps its bytes.
  if (const auto& d = sim.scenario().imu.dropouts; d.per_minute > 0) {
    w.key("dropouts").begin_object().field("per_minute", d.per_minute).field("mean_s", d.mean_s).field("max_s", d.max_s);
    w.field("samples", sum.dropped_samples).key("intervals").begin_array();
    for (const Dropout& g : sim.dropouts()) w.begin_array().value(g.t_start).value(g.t_end).end_array();
    w.end_array().end_object();
  }
  triad(w, "gyro", sim.imu_errors().gyro(), true);
  triad(w, "accel", sim.imu_errors().accel(), false);
  w.end_object();
  const auto& m = sim.magnetometer();
  w.key("magnetometer").begin_object().field("errors", m.enabled()).field("model", "m = misalignment * soft_iron * b + hard_iron + noise");
  vec(w, "hard_iron_uT", m.hard_iron_uT());
  mat(w, "soft_iron", m.soft_iron());
  mat(w, "misalignment", m.misalignment());
  w.field("noise_uT", m.enabled() ? m.parameters().noise_uT : 0.0);
  w.field("range_uT", m.parameters().range_uT).field("lsb_uT", m.parameters().lsb_uT);
  w.field("saturated_samples", m.saturated());
  // Only when set, so the meta.json of scenarios without it keeps its bytes.
  if (m.parameters().sensor_seed) w.field("sensor_seed", *m.parameters().sensor_seed);
  w.end_object();
  w.key("anomalies");
  sim.environment().describe(w);
  // Context intervals and calibration circles, from the footsteps.
  const auto& steps = sim.footsteps();
  w.key("contexts").begin_array();
  for (std::size_t i = 0; i < steps.size();) {
    std::size_t j = i;
    while (j + 1 < steps.size() && steps[j + 1].context == steps[i].context) ++j;
    const double t0 = i == 0 ? 0.0 : steps[i - 1].t_lift;
    w.begin_object().field("context", sc.contexts.empty() ? "outdoor" : sc.contexts[steps[i].context]);
    w.field("t_start", t0).field("t_end", j + 1 < steps.size() ? steps[j].t_lift : steps[j].t_lift).end_object();
    i = j + 1;
  }
  w.end_array();
  w.key("calibration_circles").begin_array();
  for (std::size_t i = 1; i < steps.size();) {
    if (!steps[i].calibration) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < steps.size() && steps[j + 1].calibration) ++j;
    w.begin_object().field("t_start", steps[i - 1].t_lift).field("t_end", steps[j].t_land);
    w.field("turn_deg", (steps[j].yaw_land - steps[i - 1].yaw_lift) * -180.0 / std::numbers::pi).end_object();
    i = j + 1;
  }
  w.end_array();
  w.end_object();
  return w.str();
}

SimulationSummary SimulationWriter::run(WalkSimulator& sim, const std::string& dir,
                                        const std::function<void(double)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir, 0, "cannot create the directory: " + ec.message());
  const std::string d = dir + "/";
  const Scenario& sc = sim.scenario();
  auto context_name = [&](int c) { return sc.contexts.empty() ? "outdoor" : sc.contexts[c].c_str(); };

  SimulationSummary sum;
  const auto& steps = sim.footsteps();
  {
    File ff(d + "footfalls.csv");
    std::fputs("index,t,x,y,z,heading_deg,context,anomaly_uT,anomaly_heading_deg\n", ff.get());
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const Footstep& s = steps[i];
      const AnomalyTruth a = anomaly_at(sim.environment(), s.p);
      std::fprintf(ff.get(), "%zu,%.6f,%.6f,%.6f,%.6f,%.4f,%s,%.4f,%.4f\n", i, s.t_heel_off(), s.p.x(), s.p.y(), s.p.z(),
                   compass_deg(s.yaw_lift), context_name(s.context), a.uT, a.heading_deg);
      if (i > 0) {
        sum.distance_m += (s.p - steps[i - 1].p).head<2>().norm();
        sum.climb_m += std::max(0.0, s.p.z() - steps[i - 1].p.z());
      }
    }
    ff.close();
  }
  sum.footfalls = steps.size();

  ImuCsvWriter imu(d + "imu.csv", true);
  File truth(d + "truth.csv");
  std::fputs("t,x,y,z,heading_deg,stance,context\n", truth.get());
  SimSample s;
  const double n = static_cast<double>(sim.sample_count());
  while (sim.next(s)) {
    if (s.dropped)
      ++sum.dropped_samples;
    else
      imu.write(s.measured);
    std::fprintf(truth.get(), "%.6f,%.6f,%.6f,%.6f,%.4f,%d,%s\n", s.measured.t, s.truth.p.x(), s.truth.p.y(),
                 s.truth.p.z(), s.heading_deg, s.truth.stance ? 1 : 0, context_name(s.truth.context));
    if (progress && (sim.samples_done() & 4095) == 0) progress(static_cast<double>(sim.samples_done()) / n);
  }
  imu.close();
  truth.close();
  sum.samples = sim.sample_count();
  sum.duration_s = static_cast<double>(sum.samples - 1) / sim.rate_hz();
  File meta(d + "meta.json");
  const std::string json = meta_json(sim, sum);
  std::fputs(json.c_str(), meta.get());
  std::fputc('\n', meta.get());
  meta.close();
  if (progress) progress(1.0);
  sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sum;
}

}  // namespace pdrnav::sim
