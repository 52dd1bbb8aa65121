// The simulator's sensor models, outputs and scenario files: noise statistics, turn-on
// bias, the ideal magnetometer's norm, determinism of the written files, parse errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "pdrnav/common/error.hpp"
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
    const Eigen::Vector3d g = s.measured.gyro, a = s.measured.accel - s.ideal.accel;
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
site: {latitude_deg: 47.0, longitude_deg: 8.0, altitude_m: 500, date: 2026-03-01}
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
  EXPECT_EQ(ff.substr(0, ff.find('\n')), "index,t,x,y,z,heading_deg,context");
  for (const auto& d : {a, b, c}) std::filesystem::remove_all(d);
}

TEST(SimScenario, ShippedScenariosLoad) {
  for (const char* name : {"short", "trail", "building", "tunnel"}) {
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
