// `pdrnav config --print CONFIG`: for every shipped deployment the printed text, saved to a
// file and loaded back, is the same configuration as the original, field by field (and so is
// its --json tree); a config that sets nothing prints the defaults; --sensor adds the
// effective profile; a bad config is the loader's one-line error, exit 1, nothing printed.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "pdrnav/config/effective_config.hpp"
#include "pdrnav/config/run_config.hpp"
#include "pdrnav/io/sensor_profile.hpp"
#include "run_config_comparison.hpp"
#include "scratch_dir_test.hpp"

namespace pdrnav {
namespace {

namespace fs = std::filesystem;
using testing::CliRun;
using testing::run_cli;

class CliConfigPrint : public testing::ScratchDirTest {
 protected:
  // stdout alone (stderr to a file of its own, returned in `err`).
  CliRun print(const std::string& args) {
    const std::string err_file = (dir_ / "stderr.txt").string();
    CliRun r = run_cli("config " + args, err_file);
    std::ifstream in(err_file);
    err.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    return r;
  }
  std::string err;
};

const std::string kConfigDir = PDRNAV_CONFIG_DIR;

TEST_F(CliConfigPrint, EveryShippedConfigPrintsAndLoadsBackTheSame) {
  const std::vector<std::string> configs = {"pdr-only.yaml",   "outdoor-trail.yaml", "indoor-hde.yaml",
                                            "tunnel-hde.yaml", "auto.yaml",          "examples/context-switch.yaml",
                                            "reference.yaml"};
  for (const auto& name : configs) {
    SCOPED_TRACE(name);
    const std::string file = kConfigDir + "/" + name;
    const CliRun r = print("--print '" + file + "'");
    ASSERT_EQ(r.status, 0) << err;
    EXPECT_EQ(err, "");
    EXPECT_EQ(r.output.rfind("# Effective configuration of " + file + ":", 0), 0u) << r.output.substr(0, 200);
    // Saved elsewhere and loaded as a deployment, it is the same one.
    const std::string saved = write("printed.yaml", r.output);
    testing::expect_same_run_config(load_run_config(file), load_run_config(saved));

    const CliRun j = print("--print '" + file + "' --json");
    ASSERT_EQ(j.status, 0) << err;
    const ConfigNode root = ConfigNode::parse(j.output, "printed.json");
    EXPECT_EQ(root.integer("format_version", 0), 1);
    EXPECT_EQ(root.text("source", ""), file);
    testing::expect_same_run_config(load_run_config(file), run_config_from(root.child("config")),
                                    testing::Scalars::as_numbers);
  }
}

TEST_F(CliConfigPrint, AConfigThatSetsNothingPrintsTheDefaults) {
  const std::string empty = write("empty.yaml", "# nothing set\n");
  const CliRun r = print("--print '" + empty + "'");
  ASSERT_EQ(r.status, 0) << err;
  RunConfig defaults;
  testing::expect_same_run_config(defaults, load_run_config(write("printed.yaml", r.output)));
  for (const char* line : {"version: 1\n", "    threshold: 2e5\n", "    gravity_mps2: 9.80665\n", "\nsite: ~",
                           "\naiding: ~", "  classifier: ~"})
    EXPECT_NE(r.output.find(line), std::string::npos) << line << "\n" << r.output;
}

TEST_F(CliConfigPrint, WithASensorTheEffectiveProfileFollows) {
  const std::string file = kConfigDir + "/pdr-only.yaml";
  const CliRun r = print("--print '" + file + "' --sensor lord-3dm-gx5-25");
  ASSERT_EQ(r.status, 0) << err;
  // --sensor overrides input.sensor, as in pdrnav run.
  EXPECT_NE(r.output.find("  sensor: lord-3dm-gx5-25\n"), std::string::npos) << r.output;
  const auto sep = r.output.find("\n---\n");
  ASSERT_NE(sep, std::string::npos) << r.output;
  // The whole text still loads as the deployment (its first document) ...
  const RunConfig back = load_run_config(write("printed.yaml", r.output));
  EXPECT_EQ(back.sensor_profile, "lord-3dm-gx5-25");
  // ... and the second document is the profile.
  const SensorProfile shipped = SensorProfile::load(kConfigDir + "/sensors/lord-3dm-gx5-25.yaml");
  testing::expect_same_sensor_profile(shipped, SensorProfile::load(write("profile.yaml", r.output.substr(sep + 5))));

  const CliRun j = print("--print '" + file + "' --sensor lord-3dm-gx5-25 --json");
  ASSERT_EQ(j.status, 0) << err;
  const ConfigNode root = ConfigNode::parse(j.output, "printed.json");
  EXPECT_EQ(root.text("sensor_profile_file", ""), kConfigDir + "/sensors/lord-3dm-gx5-25.yaml");
  testing::expect_same_sensor_profile(shipped, SensorProfile::from_config(root.child("sensor_profile")));
}

TEST_F(CliConfigPrint, ABadConfigIsTheLoadersOneLineError) {
  const std::string bad = write("bad.yaml", "version: 1\npdr:\n  detector:\n    treshold: 3\n");
  CliRun r = print("--print '" + bad + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.output, "");
  EXPECT_EQ(err, "pdrnav: error: " + bad + ":4: pdr.detector.treshold: unknown key\n");

  // A definition the plugin loader would refuse at run time is refused here already.
  const std::string aid = write("aid.yaml", "aiding:\n  instances:\n    m:\n      type: hde\n      colour: red\n");
  r = print("--print '" + aid + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(err, "pdrnav: error: " + aid + ":5: aiding.instances.m.colour: unknown key\n");

  const std::string syntax = write("syntax.yaml", "pdr:\n  filter: [unclosed\n");
  r = print("--print '" + syntax + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(err.rfind("pdrnav: error: " + syntax + ":", 0), 0u) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;

  r = print("--print '" + (dir_ / "missing.yaml").string() + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(err.find("missing.yaml: cannot open configuration file"), std::string::npos) << err;

  r = print("--print '" + kConfigDir + "/pdr-only.yaml' --sensor no-such-sensor");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(err.find("sensor profile 'no-such-sensor' not found"), std::string::npos) << err;
}

TEST_F(CliConfigPrint, HelpAndUsage) {
  const CliRun help = run_cli("config --help");
  EXPECT_EQ(help.status, 0);
  for (const char* option : {"--print", "--sensor", "--json"})
    EXPECT_NE(help.output.find(option), std::string::npos) << option << "\n" << help.output;
  EXPECT_NE(run_cli("config").status, 0);  // --print is required
}

}  // namespace
}  // namespace pdrnav
