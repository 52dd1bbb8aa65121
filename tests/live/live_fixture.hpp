#pragma once
// Live tests run real pdrnav processes (node, replay, console) talking Fast DDS on loopback;
// each test has a domain id of its own, so tests run in parallel never hear each other.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "cli_runner.hpp"
#include "scratch_dir_test.hpp"

namespace pdrnav::testing {

inline const std::string kLiveConfigDir = PDRNAV_CONFIG_DIR;
inline const std::string kWalk32 = std::string(PDRNAV_TEST_DATA_DIR) + "/lord-3dm-gx5-25/SensorConnectData_32.csv.gz";

class LiveTest : public ScratchDirTest {
 protected:
  // domain: unique per test in this binary (0..232; 100+ keeps clear of a default domain 0).
  void start_domain(int domain) { domain_ = std::to_string(domain); }

  // The common DDS options of every command.
  std::vector<std::string> dds() const { return {"--domain", domain_, "--loopback"}; }

  std::vector<std::string> cli(std::vector<std::string> args) const {
    args.insert(args.begin(), PDRNAV_CLI);
    const auto d = dds();
    args.insert(args.end(), d.begin(), d.end());
    return args;
  }

  // A copy of a shipped config in this test's folder (a magnetometer calibration file is
  // written next to it, never into the source tree).
  std::string config_copy(const std::string& name, const std::string& as) const {
    std::filesystem::create_directories(dir_ / as);
    const auto to = dir_ / as / name;
    std::filesystem::copy_file(kLiveConfigDir + "/" + name, to, std::filesystem::copy_options::overwrite_existing);
    return to.string();
  }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // The reference: `pdrnav run` of walk 32 with `config`, its track in run.csv.
  CliRun run_walk32(const std::string& config) const {
    return run_cli("run --config '" + config + "' --input '" + kWalk32 + "' --sensor lord-3dm-gx5-25 --no-progress --output '" +
                   path("run.csv") + "'");
  }

  std::string domain_ = "0";
};

}  // namespace pdrnav::testing
