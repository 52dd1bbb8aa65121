// `pdrnav config --print CONFIG`: the effective configuration, every key at the value a run
// uses (defaults filled in), as YAML that loads back to the same configuration, or as JSON.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "pdrnav/config/effective_config.hpp"
#include "pdrnav/config/run_config.hpp"
#include "pdrnav/io/sensor_profile_locator.hpp"

namespace pdrnav::cli {

namespace {
struct ConfigOptions {
  std::string config;
  std::string sensor;
  bool json = false;
};
}  // namespace

void add_config_command(CLI::App& app) {
  auto opt = std::make_shared<ConfigOptions>();
  auto* cmd = app.add_subcommand("config", "Print a deployment's effective configuration (every key, defaults filled in)");
  cmd->add_option("--print", opt->config,
                  "Deployment YAML to print with every key the host reads at its effective value; plugin params "
                  "are printed as given")
      ->required();
  cmd->add_option("--sensor", opt->sensor,
                  "Sensor profile name (config/sensors/NAME.yaml) or path: overrides input.sensor as in pdrnav run, "
                  "and the effective profile is printed too (a second YAML document)");
  cmd->add_flag("--json", opt->json, "Print one JSON object (format_version 1) instead of YAML");
  cmd->callback([opt] {
    RunConfig config = load_run_config(opt->config);
    std::optional<SensorProfile> profile;
    std::string profile_file;
    if (!opt->sensor.empty()) {
      config.sensor_profile = opt->sensor;
      if (opt->sensor != "canonical") profile_file = locate_sensor_profile(opt->sensor, opt->config);
      profile = profile_file.empty() ? SensorProfile::canonical() : SensorProfile::load(profile_file);
    }
    const SensorProfile* p = profile ? &*profile : nullptr;
    const std::string out = opt->json ? effective_config_json(config, p, profile_file) + "\n"
                                      : effective_config_yaml(config, p, profile_file);
    std::fputs(out.c_str(), stdout);
  });
}

}  // namespace pdrnav::cli
