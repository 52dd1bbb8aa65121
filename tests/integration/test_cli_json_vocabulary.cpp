// One JSON vocabulary (issue 12): every JSON document pdrnav prints or writes starts with
// format_version and pdrnav_version; the command's output names the command, and the config
// and the site where it has them, the site spelled as in a deployment's site: everywhere.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "cli_runner.hpp"
#include "pdrnav/version.hpp"
#include "scratch_dir_test.hpp"

namespace pdrnav::testing {
namespace {

const std::string kConfig = PDRNAV_CONFIG_DIR;
const std::string kWalk = std::string(PDRNAV_TEST_DATA_DIR) + "/lord-3dm-gx5-25/SensorConnectData_32.csv.gz";
const std::string kProvenance = std::string("{\"format_version\":1,\"pdrnav_version\":\"") + kVersion + "\",";

class CliJsonVocabulary : public ScratchDirTest {
 protected:
  static void expect_provenance(const std::string& json, const std::string& command) {
    EXPECT_EQ(json.rfind(kProvenance, 0), 0u) << json;
    if (!command.empty()) {
      EXPECT_NE(json.find("\"command\":\"" + command + "\""), std::string::npos) << json;
    }
  }
};

TEST_F(CliJsonVocabulary, RunNamesItsConfigSiteOriginAndTheFileItsMagnetometerKeeps) {
  std::filesystem::copy_file(kConfig + "/auto.yaml", dir_ / "auto.yaml");
  const std::string cfg = (dir_ / "auto.yaml").string();
  const CliRun r = run_cli("run --config '" + cfg + "' --sensor lord-3dm-gx5-25 --input '" + kWalk + "' --output '" +
                               (dir_ / "t.csv").string() + "' --site 46.5,6.6,380,2025-10-01 --origin 46.5191,6.5668 --json",
                           (dir_ / "err.txt").string());
  ASSERT_EQ(r.status, 0) << r.output;
  expect_provenance(r.output, "run");
  EXPECT_NE(r.output.find("\"config\":\"" + cfg + "\""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"site\":{\"lat_deg\":46.5,\"lon_deg\":6.6,\"alt_m\":380,\"date\":\"2025-10-01\"}"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("\"origin\":{\"lat_deg\":46.5191,\"lon_deg\":6.5668,\"alt_m\":0}"), std::string::npos) << r.output;
  // A magnetometer deployment writes its calibration next to the config: the run says so.
  EXPECT_NE(r.output.find("\"plugin_files\":{\"mag.calibration_file\":\"" + (dir_ / "mag-calibration.yaml").string() + "\"}"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("\"mount_yaw_deg\":"), std::string::npos) << r.output;
  const CliRun text = run_cli("run --config '" + cfg + "' --sensor lord-3dm-gx5-25 --input '" + kWalk + "' --output '" +
                              (dir_ / "t.csv").string() + "' --no-progress");
  EXPECT_NE(text.output.find("file       mag.calibration_file: " + (dir_ / "mag-calibration.yaml").string()), std::string::npos)
      << text.output;
  EXPECT_NE(text.output.find("throughput "), std::string::npos) << text.output;
  EXPECT_EQ(text.output.find("speed "), std::string::npos) << text.output;
}

TEST_F(CliJsonVocabulary, IgrfAndTheSimulatorsMetaJsonSpeakTheSameVocabulary) {
  const CliRun igrf = run_cli("igrf --lat -31.9398 --lon 115.9665 --alt-m 20 --date 2025-08-16 --json");
  ASSERT_EQ(igrf.status, 0) << igrf.output;
  expect_provenance(igrf.output, "");
  EXPECT_NE(igrf.output.find("\"site\":{\"lat_deg\":-31.9398,\"lon_deg\":115.9665,\"alt_m\":20,\"date\":\"2025-08-16\"}"),
            std::string::npos)
      << igrf.output;
  const std::string sim = (dir_ / "sim").string();
  const CliRun s = run_cli("simulate --scenario '" + kConfig + "/scenarios/short.yaml' --output '" + sim + "' --json");
  ASSERT_EQ(s.status, 0) << s.output;
  expect_provenance(s.output, "simulate");
  std::ifstream in(sim + "/meta.json");
  std::stringstream meta;
  meta << in.rdbuf();
  expect_provenance(meta.str(), "");
  // The same site object, spelled as igrf spells it, and the same field names.
  EXPECT_NE(meta.str().find("\"site\":{\"lat_deg\":-31.9398,\"lon_deg\":115.9665,\"alt_m\":20,\"date\":\"2025-08-16\"}"),
            std::string::npos)
      << meta.str().substr(0, 600);
  for (const char* key : {"\"declination_deg\":", "\"inclination_deg\":", "\"total_nT\":", "\"horizontal_nT\":", "\"decimal_year\":"}) {
    EXPECT_NE(meta.str().find(key), std::string::npos) << key;
    EXPECT_NE(igrf.output.find(key), std::string::npos) << key;
  }
}

TEST_F(CliJsonVocabulary, EveryOtherCommandsJsonCarriesItsProvenance) {
  const std::string track = (dir_ / "t.csv").string();
  ASSERT_EQ(run_cli("run --config '" + kConfig + "/pdr-only.yaml' --sensor lord-3dm-gx5-25 --input '" + kWalk +
                    "' --output '" + track + "'")
                .status,
            0);
  expect_provenance(run_cli("evaluate '" + track + "' --loop --json").output, "evaluate");
  expect_provenance(run_cli("plugins --json").output, "plugins");
  expect_provenance(run_cli("config --print '" + kConfig + "/pdr-only.yaml' --json").output, "");
}

TEST_F(CliJsonVocabulary, UsageErrorsExitTwoWithOneLine) {
  for (const char* args : {"run --config nowhere.yaml --input x --output y", "run --bogus", "igrf --lat 0 --lon 0",
                           "evaluate", "export"}) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.output;
    EXPECT_EQ(r.output.rfind("pdrnav: usage error: ", 0), 0u) << args << ": " << r.output;
    EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << args << ": more than one line: " << r.output;
  }
  // A runtime error is 1.
  EXPECT_EQ(run_cli("evaluate /nonexistent/track.csv --loop").status, 1);
}

}  // namespace
}  // namespace pdrnav::testing
