// The simulator end to end through the CLI, as a user checks a deployment before a mission:
// simulate -> run -> evaluate --truth. Every scenario must generate; the PDR-only track on
// `short` must match the truth to the baseline figures of docs/baseline.md.
#include <gtest/gtest.h>

#include "cli_runner.hpp"
#include "scratch_dir_test.hpp"
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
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
