#pragma once
// The deployment configuration of a run: which sensor, how to treat bad rows, and every
// tuning value of the PDR core. config/reference.yaml documents each key; this file is the
// one place that maps YAML keys (with units in their names) to the SI parameter structs.
#include <optional>
#include <string>
#include <vector>

#include "pdrnav/aiding/context_manager.hpp"

#include "pdrnav/config/config_node.hpp"
#include "pdrnav/core/pdr_parameters.hpp"
#include "pdrnav/geo/local_geodetic_frame.hpp"
#include "pdrnav/geo/site_field.hpp"

namespace pdrnav {

// live: what `pdrnav live` needs beyond a run (docs/live.md).
struct LiveWalkerConfig {
  std::string name;    // the walker id on the network (ImuBatch.walker)
  std::string sensor;  // its unit's profile (ranges, mount yaw); "" = input.sensor
};
// An image under the browser console's tracks (a floor plan, an orthophoto), placed by its
// south-west and north-east corners (north up; the image is not rotated).
struct MapOverlayConfig {
  std::string image;  // path; relative paths are from the config file's folder
  geo::GeodeticPoint south_west, north_east;
};
struct LiveConfig {
  // Walkers created at start (their plugins loaded before any network thread runs); others
  // are created when their first batch arrives.
  std::vector<LiveWalkerConfig> walkers;
  double status_period_s = 1.0;  // WalkerStatus publication period
  // A walker whose unit sent nothing for this long is shown as silent (console, status).
  double silent_after_s = 3.0;
  // live.map_overlay: needs the deployment's origin (the map is the ENU frame around it).
  std::optional<MapOverlayConfig> map_overlay;
};

struct RunConfig {
  std::string source;          // the file it came from ("" for built-in defaults)
  std::string sensor_profile;  // input.sensor: a profile name or path ("" = canonical CSV)
  bool skip_bad_rows = false;  // input.skip_bad_rows
  PdrParameters pdr;
  // site: where and when (IGRF-14 declination and reference field for the aids); none: the
  // aids fall back on what they can learn (e.g. a start-up field average, no declination).
  std::optional<geo::Site> site;
  // origin: the start point's WGS84 position (the track's ENU origin); with it the track gets
  // lat_deg,lon_deg,alt_m columns. Never taken from the site, which may be kilometres off.
  std::optional<geo::GeodeticPoint> origin;
  // aiding: heading-aiding instances (validated by the plugin loader, which owns that schema).
  std::optional<ConfigNode> aiding;
  // contexts: which instances are active in which environment context.
  ContextConfig contexts;
  // contexts.classifier: the automatic context classifier's definition (type, library,
  // optional, params), loaded with the aids' plugin_path by load_context_classifier().
  std::optional<ConfigNode> classifier;
  LiveConfig live;
};

// Reads and validates a run configuration; unknown keys and bad values throw ConfigError.
RunConfig load_run_config(const std::string& file);
RunConfig run_config_from(const ConfigNode& root);

}  // namespace pdrnav
