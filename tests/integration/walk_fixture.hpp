#pragma once
// Runs a bundled real walk through the whole pipeline (the same code as `pdrnav run`) and
// reads the track back, so the integration tests score exactly what a user would get.
#include <unistd.h>

#include <filesystem>
#include <string>

#include "pdrnav/config/run_config.hpp"
#include "pdrnav/eval/track_file.hpp"
#include "pdrnav/io/sensor_profile.hpp"
#include "pdrnav/pipeline/run_job.hpp"

namespace pdrnav::testing {

inline std::string data_path(const std::string& rel) { return std::string(PDRNAV_TEST_DATA_DIR) + "/" + rel; }
inline std::string config_path(const std::string& rel) { return std::string(PDRNAV_CONFIG_DIR) + "/" + rel; }

struct WalkRun {
  RunSummary summary;
  std::vector<eval::TrackRow> track;
};

inline WalkRun run_walk(const std::string& input, const std::string& sensor,
                        const std::string& config = "pdr-only.yaml") {
  RunRequest req;
  req.config = load_run_config(config_path(config));
  req.profile = SensorProfile::load(config_path("sensors/" + sensor + ".yaml"));
  req.input = data_path(input);
  const auto out = std::filesystem::temp_directory_path() /
                   ("pdrnav-it-" + std::to_string(::getpid()) + "-" + std::filesystem::path(input).stem().string() + ".csv");
  req.output = out.string();
  WalkRun r;
  r.summary = run_pipeline(req);
  r.track = eval::read_track_csv(req.output);
  std::filesystem::remove(out);
  return r;
}

}  // namespace pdrnav::testing
