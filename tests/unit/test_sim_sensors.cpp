// The simulator's sensor models, outputs and scenario files: noise statistics, turn-on
// bias, the ideal magnetometer's norm, a magnetometer fixed across seeds, determinism of the
// written files, anomaly truth at the footfalls, parse errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "pdrnav/common/error.hpp"
#include "pdrnav/eval/sim_truth.hpp"
#include "pdrnav/sim/magnetometer_model.hpp"
#include "pdrnav/sim/random_source.hpp"
#include "pdrnav/sim/scenario.hpp"
#include "pdrnav/sim/simulation_writer.hpp"
#include "pdrnav/sim/walk_simulator.hpp"

using namespace pdrnav;
using namespace pdrnav::sim;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("pdrnav_sim_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d.string();
}

}  // namespace

TEST(SimSensors, WhiteNoiseMatchesArwAndTurnOnBiasIsApplied) {
  const Scenario sc = Scenario::parse(R"(
imu:
  gyro: {bias_instability_deg_h: 0, bias_turn_on_deg_h: 3600, lsb_deg_s: 0, scale_factor_ppm: 0, misalignment_deg: 0}
  accel: {bias_instability_mg: 0, lsb_mg: 0, scale_factor_ppm: 0, misalignment_deg: 0}
gait: {start_still_s: 300, end_still_s: 1}
segments: [{type: stop, duration_s: 1}]
)",
                                      "still.yaml");
  SimulationOptions o;
  o.seed = 42;
  WalkSimulator sim(sc, o);
  Eigen::Vector3d sg = Eigen::Vector3d::Zero(), sg2 = sg, sa = sg, sa2 = sg;
  SimSample s;
  double n = 0;
  while (sim.next(s)) {
    const Eigen::Vector3d g = s.measured.gyro - s.ideal.gyro, a = s.measured.accel - s.ideal.accel;
    sg += g;
    sg2 += g.cwiseProduct(g);
    sa += a;
    sa2 += a.cwiseProduct(a);
    ++n;
  }
  const double rate = sim.rate_hz();
  const double gyro_sigma = sc.imu.gyro.noise_density * std::sqrt(rate);  // ARW 4.2 deg/sqrt(h) at 200 Hz
  const double accel_sigma = sc.imu.accel.noise_density * std::sqrt(rate);
  for (int i = 0; i < 3; ++i) {
    const double mg = sg[i] / n, ma = sa[i] / n;
    EXPECT_NEAR(std::sqrt(sg2[i] / n - mg * mg), gyro_sigma, 0.03 * gyro_sigma);
    EXPECT_NEAR(std::sqrt(sa2[i] / n - ma * ma), accel_sigma, 0.03 * accel_sigma);
    EXPECT_NEAR(mg, sim.imu_errors().gyro().turn_on_bias[i], 4.0 * gyro_sigma / std::sqrt(n));
    EXPECT_NEAR(ma, sim.imu_errors().accel().turn_on_bias[i], 4.0 * accel_sigma / std::sqrt(n));
  }
  EXPECT_GT(sim.imu_errors().gyro().turn_on_bias.norm(), 1e-3);  // 1 deg/s sigma: surely drawn
}

TEST(SimSensors, IdealMagnetometerNormEqualsIgrfTotalField) {
  const Scenario sc = Scenario::parse(R"(
site: {lat_deg: 47.0, lon_deg: 8.0, alt_m: 500, date: 2026-03-01}
gait: {start_still_s: 2, end_still_s: 1}
segments:
  - {type: circle, radius_m: 3}
  - {type: stairs, steps: 6}
  - {type: trail, length_m: 60, climb_m: 5, seed: 2}
)",
                                      "mag.yaml");
  SimulationOptions o;
  o.ideal = true;
  WalkSimulator sim(sc, o);
  const double f = sim.environment().igrf().total_nT / 1000.0;
  EXPECT_GT(f, 40.0);
  SimSample s;
  double worst = 0;
  while (sim.next(s)) worst = std::max(worst, std::abs(s.measured.mag.norm() - f));
  EXPECT_LT(worst, 1e-9);
}

// A field seen by both models of a pair: the difference of their outputs is noise only.
constexpr double kFieldX = 20.0, kFieldY = -5.0, kFieldZ = 40.0;

Eigen::Vector3d noise_of(MagnetometerModel& m) {
  const Eigen::Vector3d b(kFieldX, kFieldY, kFieldZ);
  return m.apply(b) - (m.misalignment() * m.soft_iron() * b + m.hard_iron_uT());
}

TEST(SimSensors, SensorSeedFixesTheMagnetometerAcrossRunSeeds) {
  MagnetometerParameters p;
  p.sensor_seed = 7;
  MagnetometerModel a(p, 3), b(p, 4);
  EXPECT_EQ(a.hard_iron_uT(), b.hard_iron_uT());
  EXPECT_EQ(a.soft_iron(), b.soft_iron());
  EXPECT_EQ(a.misalignment(), b.misalignment());
  EXPECT_GT(a.hard_iron_uT().norm(), 1.0);  // 10 uT sigma: drawn, not left at zero
  EXPECT_NE(noise_of(a), noise_of(b));      // the noise still follows the run seed
  p.sensor_seed = 8;
  EXPECT_NE(MagnetometerModel(p, 3).hard_iron_uT(), a.hard_iron_uT());

  p.sensor_seed.reset();
  MagnetometerModel c(p, 3), d(p, 4);
  EXPECT_NE(c.hard_iron_uT(), d.hard_iron_uT());
  EXPECT_NE(c.soft_iron(), d.soft_iron());
  EXPECT_NE(c.misalignment(), d.misalignment());
}

TEST(SimSensors, WithoutSensorSeedTheDrawsAreUnchanged) {
  // The order that runs before sensor_seed existed: hard iron (3), soft iron (6), misalignment
  // (3), then the noise, all from one stream seeded by the run seed. Old seeds keep their walks.
  MagnetometerParameters p;
  p.range_uT = 0.0;
  MagnetometerModel m(p, 5);
  RandomSource r(5 ^ 0x5DEECE66D1234567ull);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(m.hard_iron_uT()[i], r.gaussian(p.hard_iron_sigma_uT)) << i;
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) EXPECT_EQ(m.soft_iron()(i, j), (i == j ? 1.0 : 0.0) + r.gaussian(p.soft_iron_sigma));
  for (int i = 0; i < 3; ++i) r.gaussian();  // misalignment
  const Eigen::Vector3d noise = noise_of(m);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(noise[i], r.gaussian(p.noise_uT), 1e-12) << i;
}

TEST(SimScenario, SensorSeedIsParsed) {
  const auto load = [](const std::string& mag) {
    return Scenario::parse(mag + "segments: [{type: stop, duration_s: 1}]\n", "s.yaml").magnetometer.sensor_seed;
  };
  EXPECT_FALSE(load(""));
  EXPECT_EQ(load("magnetometer: {sensor_seed: 7}\n"), 7u);
  try {
    load("magnetometer: {sensor_seed: -1}\n");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("s.yaml:1: magnetometer.sensor_seed"), std::string::npos) << e.what();
  }
  for (const char* name : {"trail", "building", "tunnel"}) {
    const Scenario sc = Scenario::load(std::string(PDRNAV_CONFIG_DIR) + "/scenarios/" + name + ".yaml");
    EXPECT_TRUE(sc.magnetometer.sensor_seed) << name;
  }
}

TEST(SimSensors, SameSeedSameBytesOtherSeedOtherNoise) {
  const std::string scenario = std::string(PDRNAV_CONFIG_DIR) + "/scenarios/short.yaml";
  const std::string a = temp_dir("a"), b = temp_dir("b"), c = temp_dir("c");
  {
    SimulationOptions o;
    o.rate_hz = 100.0;
    o.seed = 5;
    WalkSimulator s1(Scenario::load(scenario), o);
    SimulationWriter::run(s1, a);
    WalkSimulator s2(Scenario::load(scenario), o);
    SimulationWriter::run(s2, b);
    o.seed = 6;
    WalkSimulator s3(Scenario::load(scenario), o);
    SimulationWriter::run(s3, c);
  }
  for (const char* f : {"/imu.csv", "/truth.csv", "/footfalls.csv", "/meta.json"}) EXPECT_EQ(slurp(a + f), slurp(b + f)) << f;
  EXPECT_NE(slurp(a + "/imu.csv"), slurp(c + "/imu.csv"));
  EXPECT_EQ(slurp(a + "/truth.csv"), slurp(c + "/truth.csv"));  // the seed changes the sensor, not the walk
  const std::string truth = slurp(a + "/truth.csv");
  EXPECT_EQ(truth.substr(0, truth.find('\n')), "t,x,y,z,heading_deg,stance,context");
  const std::string ff = slurp(a + "/footfalls.csv");
  EXPECT_EQ(ff.substr(0, ff.find('\n')), "index,t,x,y,z,heading_deg,context,anomaly_uT,anomaly_heading_deg");
  for (const auto& d : {a, b, c}) std::filesystem::remove_all(d);
}

TEST(SimScenario, ShippedScenariosLoad) {
  for (const char* name : {"short", "trail", "building", "tunnel", "yard", "building-wings", "open-hall", "tunnel-bend"}) {
    const Scenario sc = Scenario::load(std::string(PDRNAV_CONFIG_DIR) + "/scenarios/" + name + ".yaml");
    EXPECT_EQ(sc.name, name);
    EXPECT_FALSE(sc.segments.empty());
  }
}

TEST(SimScenario, ErrorsNameFileLineAndKey) {
  auto message = [](const std::string& text) {
    try {
      Scenario::parse(text, "bad.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string typo = message("segments:\n  - {type: straight, length_m: 5}\n  - {type: straight, length_m: 5, climbb_m: 1}\n");
  EXPECT_NE(typo.find("bad.yaml:3:"), std::string::npos) << typo;
  EXPECT_NE(typo.find("segments[1].climbb_m: unknown key"), std::string::npos) << typo;
  const std::string kind = message("segments:\n  - {type: teleport}\n");
  EXPECT_NE(kind.find("bad.yaml:2:"), std::string::npos) << kind;
  EXPECT_NE(kind.find("type"), std::string::npos) << kind;
  const std::string range = message("rate_hz: 5000\nsegments: [{type: stop, duration_s: 1}]\n");
  EXPECT_NE(range.find("bad.yaml:1: rate_hz"), std::string::npos) << range;
  const std::string date = message("site: {date: 2025-13-45}\nsegments: [{type: stop, duration_s: 1}]\n");
  EXPECT_NE(date.find("bad.yaml:1: site.date"), std::string::npos) << date;
  EXPECT_NE(message("segments: []\n").find("bad.yaml:1: segments"), std::string::npos);
}

// `imu.sampling: average` is the mean of the motion over each sample's interval: at 60 Hz it
// matches the mean of a 960 Hz ideal log over the same interval, which the instant does not
// (the heel strike's 40 Hz burst). A bad value names its key.
TEST(SimSensors, AverageSamplingIsTheMeanOverTheInterval) {
  const std::string walk = "gait: {start_still_s: 1, end_still_s: 1}\nsegments: [{type: straight, length_m: 8}]\n";
  auto samples = [&](const std::string& sampling, double rate) {
    const Scenario sc = Scenario::parse("imu: {sampling: " + sampling + "}\n" + walk, "walk.yaml");
    SimulationOptions o;
    o.ideal = true;
    o.rate_hz = rate;
    WalkSimulator sim(sc, o);
    std::vector<Eigen::Vector3d> accel;
    SimSample x;
    while (sim.next(x)) accel.push_back(x.ideal.accel);
    return accel;
  };
  const auto fine = samples("point", 960.0), point = samples("point", 60.0), average = samples("average", 60.0);
  ASSERT_EQ(point.size(), average.size());
  double err_point = 0.0, err_average = 0.0;
  for (std::size_t k = 1; 16 * k + 8 < fine.size() && k < point.size(); ++k) {
    Eigen::Vector3d mean = 0.5 * (fine[16 * k - 8] + fine[16 * k + 8]);  // trapezoid over the interval
    for (std::size_t j = 16 * k - 7; j <= 16 * k + 7; ++j) mean += fine[j];
    mean /= 16.0;
    err_point = std::max(err_point, (point[k] - mean).norm());
    err_average = std::max(err_average, (average[k] - mean).norm());
  }
  std::printf("[ figures  ] 60 Hz vs the 960 Hz mean: point %.2f m/s^2, average %.3f m/s^2 at worst\n", err_point, err_average);
  EXPECT_GT(err_point, 5.0);  // m/s^2: the instant misses the burst's mean by g's
  EXPECT_LT(err_average, 0.1 * err_point);
  try {
    Scenario::parse("imu: {sampling: sometimes}\n" + walk, "bad.yaml");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:1: imu.sampling"), std::string::npos) << e.what();
  }
}

// Dropouts lose samples on the way to the logger: the samples kept are those of the same seed
// without dropouts (their own random stream), the truth keeps every sample, and the gaps come
// at the configured rate and lengths.
TEST(SimSensors, DropoutsLoseSamplesAndLeaveTheOtherDrawsAlone) {
  const std::string walk = "gait: {start_still_s: 2, end_still_s: 1}\nsegments: [{type: straight, length_m: 300}]\n";
  auto run = [&](const std::string& imu) {
    WalkSimulator sim(Scenario::parse(imu + walk, "walk.yaml"));
    std::vector<SimSample> out;
    SimSample x;
    while (sim.next(x)) out.push_back(x);
    return std::make_pair(out, sim.dropouts());
  };
  const auto [plain, none] = run("");
  const auto [lossy, gaps] = run("imu: {dropouts: {per_minute: 20, mean_s: 0.2, max_s: 0.5}}\n");
  ASSERT_EQ(plain.size(), lossy.size());
  EXPECT_TRUE(none.empty());
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < plain.size(); ++i) {
    EXPECT_EQ(plain[i].measured.gyro, lossy[i].measured.gyro) << i;
    EXPECT_EQ(plain[i].truth.p, lossy[i].truth.p) << i;
    dropped += lossy[i].dropped;
  }
  const double minutes = static_cast<double>(plain.size()) / 200.0 / 60.0;
  std::printf("[ figures  ] %.1f min: %zu dropouts, %zu samples dropped\n", minutes, gaps.size(), dropped);
  EXPECT_NEAR(static_cast<double>(gaps.size()) / minutes, 20.0, 10.0);
  for (const Dropout& g : gaps) {
    EXPECT_LE(g.t_end - g.t_start, 0.5 + 1e-12);
    EXPECT_GE(g.t_end - g.t_start, 1.0 / 200.0 - 1e-12);
  }
  // About per_minute x mean length of the time (less: lengths are capped at max_s).
  EXPECT_NEAR(static_cast<double>(dropped) / static_cast<double>(plain.size()), 20.0 * 0.2 / 60.0, 0.03);
  try {
    Scenario::parse("imu: {dropouts: {per_minute: -1}}\n" + walk, "bad.yaml");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:1: imu.dropouts.per_minute"), std::string::npos) << e.what();
  }
}

namespace {

// footfalls.csv of a 40 m straight walk, ideal sensors, with `anomalies` (YAML) added, read
// back with pdrnav's truth reader; path_m of each footstep alongside.
std::vector<eval::SimFootfall> footfalls(const std::string& anomalies, const std::string& name,
                                         std::vector<double>& path_m) {
  const Scenario sc = Scenario::parse("gait: {start_still_s: 2, end_still_s: 1}\n"
                                      "segments: [{type: straight, length_m: 40}]\n" + anomalies,
                                      name + ".yaml");
  SimulationOptions o;
  o.ideal = true;
  WalkSimulator sim(sc, o);
  const std::string dir = temp_dir(name);
  SimulationWriter::run(sim, dir);
  path_m.clear();
  for (const Footstep& f : sim.footsteps()) path_m.push_back(f.path_m);
  auto rows = eval::read_sim_footfalls_csv(dir + "/footfalls.csv");
  std::filesystem::remove_all(dir);
  return rows;
}

}  // namespace

TEST(SimSensors, FootfallsCarryTheAnomalyTruth) {
  std::vector<double> path;
  // A strong dipole 0.3 m under the path at 20 m; it falls to 0.1 uT within ~5 m.
  const auto rows = footfalls("anomalies: [{type: dipole, at_path_m: 20, depth_m: 0.3, moment_Am2: [20, 0, 80]}]\n",
                              "anomaly", path);
  ASSERT_EQ(rows.size(), path.size());
  double near_uT = 0, near_deg = 0, far_uT = 0;
  int near = 0, far = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_FALSE(std::isnan(rows[i].anomaly_uT)) << i;
    EXPECT_GE(rows[i].anomaly_heading_deg, 0.0);
    EXPECT_LE(rows[i].anomaly_heading_deg, 180.0);
    const double d = std::abs(path[i] - 20.0);
    if (d < 1.0) {
      near_uT = std::max(near_uT, rows[i].anomaly_uT);
      near_deg = std::max(near_deg, rows[i].anomaly_heading_deg);
      ++near;
    } else if (d > 10.0) {
      far_uT = std::max(far_uT, rows[i].anomaly_uT);
      EXPECT_EQ(rows[i].anomaly_heading_deg, 0.0) << i;
      ++far;
    }
  }
  ASSERT_GT(near, 0);
  ASSERT_GT(far, 10);
  EXPECT_GT(near_uT, 10.0);
  EXPECT_GT(near_deg, 5.0);
  EXPECT_EQ(far_uT, 0.0);  // outside the dipole's extent: not evaluated at all

  for (const auto& r : footfalls("", "no_anomaly", path)) {
    EXPECT_EQ(r.anomaly_uT, 0.0) << r.index;
    EXPECT_EQ(r.anomaly_heading_deg, 0.0) << r.index;
  }
}

namespace {

// footfalls.csv of a walk into a building, up a stair and back along the first floor (ideal
// sensors), with a floor-slab field of the given footprint.
std::vector<eval::SimFootfall> slab_walk(const std::string& footprint, const std::string& name) {
  const Scenario sc = Scenario::parse(
      "gait: {start_still_s: 2, end_still_s: 1}\n"
      "segments:\n"
      "  - {type: straight, length_m: 30, context: outdoor}\n"
      "  - {type: straight, length_m: 20, context: indoor}\n"
      "  - {type: stairs, steps: 20, direction: up}\n"
      "  - {type: arc, radius_m: 2, angle_deg: 180}\n"
      "  - {type: straight, length_m: 20}\n"
      "anomalies: [{type: dipole_field, name: slab, context: indoor, footprint: " + footprint +
          ", margin_m: 1.5, density_per_m2: 20, moment_sigma_Am2: 0.35, z_min_m: -0.3, z_max_m: -0.1, "
          "min_distance_m: 0.05, seed: 3}]\n",
      name + ".yaml");
  SimulationOptions o;
  o.ideal = true;
  WalkSimulator sim(sc, o);
  const std::string dir = temp_dir(name);
  SimulationWriter::run(sim, dir);
  auto rows = eval::read_sim_footfalls_csv(dir + "/footfalls.csv");
  std::filesystem::remove_all(dir);
  return rows;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? std::nan("") : v[v.size() / 2];
}

}  // namespace

// footprint: steps puts the slab under every floor walked (the first floor's own, 3.4 m up),
// and nowhere away from the footsteps; the bounding box lies at the first footstep's floor.
TEST(SimSensors, StepsFootprintFollowsTheFloorsWalked) {
  for (const std::string footprint : {"steps", "box"}) {
    SCOPED_TRACE(footprint);
    std::vector<double> ground, upstairs;
    for (const auto& r : slab_walk(footprint, "slab_" + footprint)) {
      if (r.context == "indoor" && r.z < 0.1) ground.push_back(r.anomaly_uT);
      if (r.context == "indoor" && r.z > 3.3) upstairs.push_back(r.anomaly_uT);
      // Outdoors, farther than the margin and the cutoff (2.5 m) from the first indoor step
      if (r.context == "outdoor" && r.y < 25.0) {  // walking north
        EXPECT_EQ(r.anomaly_uT, 0.0) << r.index;
      }
    }
    ASSERT_GT(ground.size(), 10u);
    ASSERT_GT(upstairs.size(), 10u);
    // The slab 10-30 cm under the foot: several uT at a typical footfall.
    EXPECT_GT(median(ground), 3.0);
    if (footprint == "steps") {
      EXPECT_GT(median(upstairs), 3.0);
    } else {
      EXPECT_LT(median(upstairs), 0.1);  // the ground floor's slab, 3.4 m below
    }
  }
}

TEST(SimScenario, FootprintErrorsNameFileLineAndKey) {
  auto message = [](const std::string& anomaly) {
    try {
      Scenario::parse("segments: [{type: straight, length_m: 5, context: indoor}]\nanomalies:\n  - " + anomaly + "\n",
                      "fp.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string polygon =
      message("{type: dipole_field, points_m: [[0, 0], [1, 0], [1, 1]], footprint: steps}");
  EXPECT_NE(polygon.find("fp.yaml:3: anomalies[0].footprint: needs a context"), std::string::npos) << polygon;
  const std::string margin = message("{type: dipole_field, context: indoor, footprint: steps, margin_m: 0}");
  EXPECT_NE(margin.find("fp.yaml:3: anomalies[0].margin_m: must be > 0"), std::string::npos) << margin;
  const std::string kind = message("{type: dipole_field, context: indoor, footprint: floor}");
  EXPECT_NE(kind.find("fp.yaml:3: anomalies[0].footprint"), std::string::npos) << kind;
  EXPECT_EQ(message("{type: dipole_field, context: indoor, footprint: steps, density_per_m2: 100}"), "no error");
}

// meta.json is the truth a bias estimate is scored against; it is written after the walk, when
// the Gauss-Markov state has wandered away from where it started (it once wrote that end state
// as the t = 0 one). The start and end biases must be those the samples carry then.
TEST(SimSensors, TruthRecordsTheBiasAtTheStartAndAtTheEndOfTheWalk) {
  const Scenario sc = Scenario::parse(R"(
imu:
  gyro: {noise_deg_sqrt_h: 0, bias_turn_on_deg_h: 360, bias_instability_deg_h: 360, bias_correlation_s: 20,
         lsb_deg_s: 0, scale_factor_ppm: 0, misalignment_deg: 0}
  accel: {noise_ug_sqrt_hz: 0, bias_instability_mg: 5, bias_correlation_s: 20, lsb_mg: 0, scale_factor_ppm: 0, misalignment_deg: 0}
gait: {start_still_s: 120, end_still_s: 1}
segments: [{type: stop, duration_s: 1}]
)",
                                      "wander.yaml");
  SimulationOptions o;
  o.seed = 5;
  WalkSimulator sim(sc, o);
  const ImuErrorModel::Triad& g = sim.imu_errors().gyro();
  const ImuErrorModel::Triad& a = sim.imu_errors().accel();
  const Eigen::Vector3d g_start = g.turn_on_bias + g.initial_instability, a_start = a.turn_on_bias + a.initial_instability;
  SimSample s;
  Eigen::Vector3d g_first = Eigen::Vector3d::Zero(), a_first = g_first, g_last = g_first, a_last = g_first;
  bool first = true;
  while (sim.next(s)) {
    g_last = s.measured.gyro - s.ideal.gyro;
    a_last = s.measured.accel - s.ideal.accel;
    if (first) g_first = g_last, a_first = a_last, first = false;
  }
  // One 5-ms step of a 20-s process moves each axis by 2.2 % of its sigma (1 sigma): 0.1 is ~4 sigma of the norm.
  EXPECT_LT((g_first - g_start).norm(), 0.1 * g.spec.bias_instability_sigma);
  EXPECT_LT((a_first - a_start).norm(), 0.1 * a.spec.bias_instability_sigma);
  EXPECT_LT((g_last - g.bias()).norm(), 1e-12);
  EXPECT_LT((a_last - a.bias()).norm(), 1e-12);
  EXPECT_GT((g_last - g_first).norm(), 0.3 * g.spec.bias_instability_sigma);  // six correlation times: it moved

  const std::string meta = SimulationWriter::meta_json(sim, SimulationSummary{});
  EXPECT_NE(meta.find("\"initial_instability_rad_s\""), std::string::npos);
  EXPECT_NE(meta.find("\"final_bias_rad_s\""), std::string::npos);
  EXPECT_NE(meta.find("\"final_bias_mps2\""), std::string::npos);
}
