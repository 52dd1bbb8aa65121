#pragma once
// Creates every heading-aiding instance a configuration declares, and its context classifier. Schema of the `aiding`
// section (relative paths are relative to the config file's directory):
//
//   aiding:
//     plugin_path: [some/dir]     # optional; searched before $PDRNAV_PLUGIN_PATH
//     instances:                  # map: instance name -> definition, in document order
//       mag:                      # instance name: letters, digits, '_', '-', '.'
//         type: magnetometer      # plugin name: library pdrnav_<type, '-' as '_'>.so on the
//                                 #   search path (see PluginSearchPath)
//         library: path/to/x.so   # optional explicit file instead of the type lookup (with
//                                 #   type too, the library must declare that name)
//         optional: false         # true: a load/create failure is a warning, not an error
//         isolation: process      # process: the plugin runs in a child process of its own
//                                 #   (IsolatedHeadingAid); in-process: dlopen'd into pdrnav.
//                                 #   Default: in-process for a built-in (a plugin pdrnav ships:
//                                 #   magnetometer, hde, null, fixed-offset; found by type in
//                                 #   pdrnav's own plugin directories), process for everything
//                                 #   else (plugin_path, $PDRNAV_PLUGIN_PATH, an explicit library)
//         timeout_ms: 2000        # isolated only: the watchdog; a call unanswered this long
//                                 #   kills the child and disables the instance
//         params: { ... }         # the instance's own parameters (read by the plugin; keys
//                                 #   it did not read by the end of create are rejected)
//
// Errors: a malformed definition or an unknown key (in a definition or in params) throws
// ConfigError "FILE:LINE: key.path: what", optional or not. A library that cannot be found
// or loaded, or a create that fails, throws PluginError "FILE:LINE: heading aid 'NAME': why",
// or for an optional instance appends that line to `warnings` (and logs it) and goes on.
//
// Only `plugin_path` and `instances` are read from the section: the caller owns any other
// keys of `aiding` and calls reject_unknown_keys() on it once it has read its own.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "pdrnav/aiding/context_classifier.hpp"
#include "pdrnav/aiding/heading_aid.hpp"
#include "pdrnav/aiding/plugin_log_sink.hpp"
#include "pdrnav/config/config_node.hpp"
#include "pdrnav/geo/site_field.hpp"

namespace pdrnav {

// config_file: the file the section came from ("" = aiding_section.file()), for relative paths.
// site: the deployment's reference field, offered to every instance (site_field service).
// file_tag: one walker's name when a node hosts several (`pdrnav live`): every "_file"
// parameter then names that walker's own file (tagged_file_path), so one foot unit's
// calibration is never another's.
std::vector<std::unique_ptr<HeadingAid>> load_heading_aids(const ConfigNode& aiding_section,
                                                           const std::string& config_file, PluginLogSink log,
                                                           std::vector<std::string>& warnings,
                                                           const std::optional<geo::SiteField>& site = std::nullopt,
                                                           const std::string& file_tag = "");

// The classifier's instance name (in messages, the aid log and the summary).
inline constexpr const char* kClassifierInstanceName = "classifier";

// The context classifier of `contexts.classifier` (type, library, optional, isolation,
// timeout_ms, params; the same rules as an aid's definition, found on the aids' plugin_path; a
// library of the other kind is refused). Isolated like an aid, by the same default: in-process
// for the built-in `environment` found by type in pdrnav's own plugin directories, a child
// process (IsolatedContextClassifier) for every other library. Errors as for an aid, with the
// role "context classifier" ("FILE:LINE: context classifier 'classifier': why"). Returns
// nullptr for an optional classifier that failed (after a warning).
std::unique_ptr<ContextClassifier> load_context_classifier(const ConfigNode& definition,
                                                           const std::optional<ConfigNode>& aiding_section,
                                                           const std::string& config_file, PluginLogSink log,
                                                           std::vector<std::string>& warnings,
                                                           const std::optional<geo::SiteField>& site = std::nullopt,
                                                           const std::string& file_tag = "");

// The files the instances' parameters name (every params key ending in "_file", resolved as
// the plugin's path service resolves it), as "INSTANCE.KEY" -> path: a plugin may read and
// write them (the magnetometer module keeps its calibration in one), so the run summary says
// where they are. Nothing is validated here; load_heading_aids does that.
std::vector<std::pair<std::string, std::string>> plugin_file_parameters(const ConfigNode& aiding_section,
                                                                       const std::string& file_tag = "");

// "dir/mag-calibration.yaml" tagged "red" -> "dir/mag-calibration.red.yaml" ("" leaves it).
std::string tagged_file_path(const std::string& path, const std::string& tag);

}  // namespace pdrnav
