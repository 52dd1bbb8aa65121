// The simulator end to end through the CLI, as a user checks a deployment before a mission:
// simulate -> run -> evaluate --truth. Every scenario must generate; the PDR-only track on
// `short` must match the truth to the baseline figures of docs/baseline.md.
#include <gtest/gtest.h>

#include "cli_runner.hpp"
#include "scratch_dir_test.hpp"
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

using pdrnav::testing::json_number;

// Runs pdrnav with these arguments; expects success and returns what it printed.
std::string capture(const std::string& args) {
  const pdrnav::testing::CliRun r = pdrnav::testing::run_cli(args);
  EXPECT_EQ(r.status, 0) << args << "\n" << r.output;
  return r.output;
}

using SimulatedWalks = pdrnav::testing::ScratchDirTest;

TEST_F(SimulatedWalks, ShortScenarioPdrOnlyMatchesItsBaseline) {
  const std::string out = (dir_ / "short").string();
  const std::string sim = capture(std::string("simulate --scenario ") + PDRNAV_CONFIG_DIR + "/scenarios/short.yaml --output " +
                                  out + " --seed 1 --json");
  EXPECT_GT(json_number(sim, "distance_m"), 300.0);
  for (const char* f : {"imu.csv", "truth.csv", "footfalls.csv", "meta.json"}) EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  capture(std::string("run --config ") + PDRNAV_CONFIG_DIR + "/pdr-only.yaml --input " + out + "/imu.csv --output " + out +
          "/track.csv --no-progress --json");
  const std::string score = capture("evaluate --truth " + out + " " + out + "/track.csv --align 5 --json");
  std::printf("%s", score.c_str());
  EXPECT_EQ(json_number(score, "missed"), 0.0);
  // docs/baseline.md, seed 1 (the rolling foot): mean 0.71 %, max 1.11 %.
  EXPECT_LT(json_number(score, "mean_pct"), 0.9);
  EXPECT_LT(json_number(score, "max_pct"), 1.5);
}

// The summary's bias estimates are the filter's, in the units their keys say: on a walk whose
// gyro has a constant turn-on bias of 0.2 deg/s per axis (1 sigma) and nothing else drifting,
// each axis must come out within 3 sigma (+ 0.01 deg/s) of the simulator's truth, and the
// truth is large enough that a wrong sign, axis or unit fails. The accelerometer's horizontal
// axes too; its z axis also carries the scale-factor error times g, so it is not compared.
TEST_F(SimulatedWalks, RunReportsTheSensorBiasesItLearntAgainstTheSimulatorsTruth) {
  const fs::path scenario = dir_ / "biased.yaml";
  fs::copy_file(fs::path(PDRNAV_CONFIG_DIR) / "scenarios/short.yaml", scenario);
  std::ofstream(scenario, std::ios::app)
      << "imu: {gyro: {bias_turn_on_deg_h: 720, bias_instability_deg_h: 0}, accel: {bias_turn_on_mg: 5, bias_instability_mg: 0}}\n";
  const std::string out = (dir_ / "sim").string();
  capture("simulate --scenario " + scenario.string() + " --output " + out + " --seed 3 --no-progress --json");
  std::ifstream meta_file(out + "/meta.json");
  const std::string meta((std::istreambuf_iterator<char>(meta_file)), std::istreambuf_iterator<char>());
  const std::string run = capture(std::string("run --config ") + PDRNAV_CONFIG_DIR + "/pdr-only.yaml --input " + out +
                                  "/imu.csv --output " + out + "/track.csv --no-progress --json");
  const double deg = 180.0 / std::numbers::pi;
  const auto gyro_truth = pdrnav::testing::json_vector3(meta, "turn_on_bias_rad_s");
  const auto accel_truth = pdrnav::testing::json_vector3(meta, "turn_on_bias_mps2");
  const auto gyro = pdrnav::testing::json_vector3(run, "gyro_bias_deg_s");
  const auto gyro_sigma = pdrnav::testing::json_vector3(run, "gyro_bias_sigma_deg_s");
  const auto accel = pdrnav::testing::json_vector3(run, "accel_bias_mps2");
  const auto accel_sigma = pdrnav::testing::json_vector3(run, "accel_bias_sigma_mps2");
  double largest = 0.0;
  for (int i = 0; i < 3; ++i) {
    largest = std::max(largest, std::abs(gyro_truth[i] * deg));
    EXPECT_GT(gyro_sigma[i], 0.0) << i;
    EXPECT_NEAR(gyro[i], gyro_truth[i] * deg, 3.0 * gyro_sigma[i] + 0.01) << "gyro axis " << i << "\n" << run;
  }
  EXPECT_GT(largest, 0.2) << "seed 3 must draw a bias that tells sign, axis and unit apart";
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(accel[i], accel_truth[i], 3.0 * accel_sigma[i]) << "accel axis " << i << "\n" << run;
  }
  // The estimate at the first footfall is reported too (what the start rest gave).
  EXPECT_FALSE(std::isnan(pdrnav::testing::json_vector3(run, "first_footfall_gyro_bias_deg_s")[2])) << run;
}

TEST_F(SimulatedWalks, EveryShippedScenarioGenerates) {
  for (const char* sc : {"short", "trail", "building", "tunnel"}) {
    const std::string out = (dir_ / sc).string();
    const std::string sim = capture(std::string("simulate --scenario ") + PDRNAV_CONFIG_DIR + "/scenarios/" + sc +
                                    ".yaml --output " + out + " --seed 7 --json");
    EXPECT_GT(json_number(sim, "footfalls"), 100.0) << sc;
    EXPECT_GT(fs::file_size(fs::path(out) / "imu.csv"), 1000u) << sc;
    fs::remove_all(out);  // trail alone is about 100 MB
  }
}

}  // namespace
