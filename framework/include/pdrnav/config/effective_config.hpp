#pragma once
// The effective configuration of a run (`pdrnav config --print`): a loaded RunConfig written
// back with every key the host reads at the value a run uses (defaults filled in), nested and
// spelled as the loader reads it, so the text loads back to the same RunConfig. Angles are
// printed as the shortest degrees that load back to the same radians.
//
// Plugin subtrees (an aid's or the classifier's `params`) belong to the plugin, which alone
// knows its defaults and checks its keys when it is created: they are printed as given. The
// host's keys of each definition are checked as the loader checks them (ConfigError), and the
// default isolation is resolved as a run would resolve it (it depends on where the library
// is found), without opening any library.
#include <string>

#include "pdrnav/config/run_config.hpp"
#include "pdrnav/io/sensor_profile.hpp"

namespace pdrnav {

// YAML text with comments (the header, the defaults that depend on this machine, the plugin
// subtrees given as written). With a profile, a second YAML document follows ("---"): the
// profile as a profile file (config/sensors/*.yaml) that loads back to the same profile
// (profile_file: where it was found; "" for the canonical CSV, which has no file and is only
// named in a comment). The run configuration is the stream's first document, which is what
// load_run_config() reads, so the whole text still loads as the configuration.
std::string effective_config_yaml(const RunConfig& config, const SensorProfile* profile = nullptr,
                                  const std::string& profile_file = "");

// The same trees as one JSON object: {"format_version": 1, "source": FILE, "config": {...}}
// and, with a profile, "sensor_profile_file" ("" for the canonical CSV) and "sensor_profile".
// Plugin subtrees' scalars become JSON numbers, true/false or null where they read as such.
std::string effective_config_json(const RunConfig& config, const SensorProfile* profile = nullptr,
                                  const std::string& profile_file = "");

}  // namespace pdrnav
