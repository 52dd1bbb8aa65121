// pdrnav console: watch a team on DDS (docs/live.md): a line per walker, a JSON summary, or
// KML/GeoJSON files kept up to date for a map. Joins late: the footfalls' history comes along.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "commands.hpp"
#include "dds_options.hpp"
#include "pdrnav/common/json_provenance.hpp"
#include "pdrnav/common/json_writer.hpp"
#include "pdrnav/config/run_config.hpp"
#include "pdrnav/export/geojson_track_exporter.hpp"
#include "pdrnav/export/geodetic_track.hpp"
#include "pdrnav/export/kml_track_exporter.hpp"
#include "pdrnav/io/atomic_file_writer.hpp"
#include "pdrnav/live/team_tracks.hpp"
#include "pdrnav/live/team_watcher.hpp"
#include "pdrnav/web/team_feed.hpp"
#include "pdrnav/web/web_console.hpp"

namespace pdrnav::cli {

namespace {

struct ConsoleOptions {
  double duration_s = 0.0, silent_after_s = 3.0;
  bool json = false, footfalls = false, no_progress = false;
  std::string kml, geojson, origin, config;
  std::string http, http_token, leaflet_dir = "/usr/share/javascript/leaflet";
  live::DdsOptions dds;
};

// The browser console's settings from the command line and the deployment (origin, overlay,
// contexts). Throws CLI::ValidationError naming the option.
web::WebConsoleOptions web_options(const ConsoleOptions& o, const std::optional<geo::LocalGeodeticFrame>& origin,
                                   const std::optional<RunConfig>& deployment) {
  web::WebConsoleOptions w;
  try {
    std::tie(w.host, w.port) = web::parse_http_address(o.http);
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError("--http", e.what());
  }
  w.token = o.http_token;
  // Anyone on the site network could steer the team: off loopback, a token always.
  if (w.token.empty() && !web::is_loopback_host(w.host)) w.token = web::make_token();
  w.leaflet_dir = o.leaflet_dir;
  w.origin = origin;
  w.secure = o.dds.secure;
  if (deployment) {
    for (const auto& [context, instances] : deployment->contexts.active)
      if (std::find(w.contexts.begin(), w.contexts.end(), context) == w.contexts.end()) w.contexts.push_back(context);
    // Placed around the deployment's own origin (the config loader requires one with an
    // overlay): the nodes' ENU frame, whatever --origin says for the exports.
    if (const auto& m = deployment->live.map_overlay)
      w.overlay = web::overlay_in_frame(m->image, m->south_west, m->north_east,
                                        geo::LocalGeodeticFrame(*deployment->origin));
  }
  return w;
}

using live::compass_deg;

using live::context_is_automatic;
using live::current_context;
using live::distance_m;
using live::news_age_s;

// A walker that cannot be placed on the Earth is left off the maps (the others and the
// console go on), with one warning for it.
std::vector<GeodeticTrack> map_tracks(const std::vector<live::WalkerView>& walkers,
                                      const std::optional<geo::LocalGeodeticFrame>& origin,
                                      std::set<std::string>& warned) {
  std::vector<std::string> unplaced;
  auto tracks = live::geodetic_tracks(walkers, origin, unplaced);
  for (const auto& name : unplaced)
    if (warned.insert(name).second)
      std::fprintf(stderr,
                   "pdrnav: warning: walker %s: its node has no origin (footfalls without lat/lon): left off the "
                   "maps; give --origin LAT,LON[,ALT_M]\n",
                   name.c_str());
  return tracks;
}

void write_maps(const ConsoleOptions& o, const std::vector<live::WalkerView>& walkers,
                const std::optional<geo::LocalGeodeticFrame>& origin, std::set<std::string>& unplaced) {
  const auto tracks = map_tracks(walkers, origin, unplaced);
  if (!o.kml.empty()) write_file_atomically(o.kml, KmlTrackExporter().document(tracks, "pdrnav console"));
  if (!o.geojson.empty()) write_file_atomically(o.geojson, GeoJsonTrackExporter().document(tracks));
}

std::string walker_line(const live::WalkerView& v) {
  char buf[512];
  const auto& f = v.last_footfall;
  const auto& s = v.status;
  std::string warning;
  if (s && s->warnings()) {
    warning = "  " + std::to_string(s->warnings()) + " warnings";
    const std::string last = s->last_warning().to_string();
    if (!last.empty()) warning += ": " + (last.size() > 60 ? last.substr(0, 57) + "..." : last);
  }
  const std::string aid = s ? s->active_aid().to_string() : "";
  std::snprintf(buf, sizeof buf, "%-12s x %8.1f y %8.1f %8.1f m %5zu ff  %-8s %-4s aid %-10s %5.1f s%s%s", v.name.c_str(),
                f ? f->x() : 0.0, f ? f->y() : 0.0, distance_m(v), v.footfall_count, current_context(v).c_str(),
                context_is_automatic(v) ? "auto" : "set", aid.empty() ? "-" : aid.c_str(), news_age_s(v),
                v.silent ? "  SILENT" : "", warning.c_str());
  return buf;
}

// The terminal view: in place on a terminal, else a block of lines each time.
class TeamView {
 public:
  TeamView(int domain, bool in_place) : domain_(domain), in_place_(in_place) {}
  void draw(const std::vector<live::WalkerView>& walkers) {
    if (in_place_ && drawn_) std::printf("\033[%zuA", drawn_);  // back to the header
    std::printf("%spdrnav console: domain %d, %zu walker%s\n", in_place_ ? "\r\033[K" : "", domain_, walkers.size(),
                walkers.size() == 1 ? "" : "s");
    for (const auto& v : walkers) std::printf("%s%s\n", in_place_ ? "\r\033[K" : "", walker_line(v).c_str());
    drawn_ = walkers.size() + 1;
    std::fflush(stdout);
  }

 private:
  int domain_;
  bool in_place_;
  std::size_t drawn_ = 0;  // lines of the last draw
};

void print_json(const ConsoleOptions& o, const std::vector<live::WalkerView>& walkers) {
  JsonWriter w;
  w.begin_object();
  write_json_provenance(w);
  w.field("command", "console").field("domain", o.dds.domain).field("silent_after_s", o.silent_after_s);
  w.key("walkers").begin_array();
  for (const auto& v : walkers) {
    const auto& f = v.last_footfall;
    const auto& s = v.status;
    // Absent (no footfall or no status yet): null, not a made-up zero.
    auto opt_num = [&w](const char* k, bool have, auto value) {
      w.key(k);
      if (have) {
        w.value(value);
      } else {
        w.null();
      }
    };
    w.begin_object().field("name", v.name).field("color", v.color.rgb_hex()).field("footfalls", v.footfall_count);
    w.field("distance_m", distance_m(v));
    opt_num("last_t", f.has_value(), f ? f->t() : 0.0);
    opt_num("last_x", f.has_value(), f ? f->x() : 0.0);
    opt_num("last_y", f.has_value(), f ? f->y() : 0.0);
    opt_num("heading_deg", f.has_value(), f ? compass_deg(f->heading_rad()) : 0.0);
    w.field("context", current_context(v)).field("context_automatic", context_is_automatic(v));
    opt_num("source", f.has_value(), f ? f->source().to_string() : std::string());
    w.field("silent", v.silent).field("age_s", news_age_s(v));
    opt_num("samples_received", s.has_value(), s ? s->samples_received() : 0ULL);
    opt_num("samples_dropped", s.has_value(), s ? s->samples_dropped() : 0ULL);
    opt_num("batches_lost", s.has_value(), s ? s->batches_lost() : 0ULL);
    opt_num("warnings", s.has_value(), s ? s->warnings() : 0ULL);
    opt_num("last_warning", s.has_value(), s ? s->last_warning().to_string() : std::string());
    opt_num("active_aid", s.has_value(), s ? s->active_aid().to_string() : std::string());
    if (o.footfalls) {
      w.key("track").begin_array();
      for (const auto& p : v.footfalls)
        w.begin_object()
            .field("step", p.step())
            .field("t", p.t())
            .field("x", p.x())
            .field("y", p.y())
            .field("z", p.z())
            .field("heading_deg", compass_deg(p.heading_rad()))
            .field("source", p.source().to_string())
            .field("context", p.env_context().to_string())
            .field("context_automatic", p.context_automatic())
            .end_object();
      w.end_array();
    }
    w.end_object();
  }
  w.end_array().end_object();
  std::printf("%s\n", w.str().c_str());
}

}  // namespace

void add_console_command(CLI::App& app) {
  auto opt = std::make_shared<ConsoleOptions>();
  CLI::App* cmd = app.add_subcommand(
      "console", "Watch the walkers on DDS: a line each (redrawn every second), a JSON summary, or live KML/GeoJSON maps");
  cmd->add_option("--duration", opt->duration_s,
                  "Stop after S seconds (at least 1 s after meeting a node, so a late one still hands over its tracks; "
                  "default: at SIGINT/SIGTERM)")
      ->check(finite_number())
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", opt->json, "Print nothing while watching; at the end one JSON object (each walker's figures)");
  cmd->add_flag("--footfalls", opt->footfalls, "With --json: also every walker's track (each footfall)");
  cmd->add_option("--silent-after", opt->silent_after_s,
                  "A walker is SILENT after S seconds without news or without samples at its node")
      ->check(finite_number())
      ->check(CLI::PositiveNumber)
      ->default_val(3.0);
  cmd->add_option("--kml", opt->kml, "Keep this KML file of every track up to date (rewritten whole, at most once a second)");
  cmd->add_option("--geojson", opt->geojson, "Keep this GeoJSON file of every track up to date");
  cmd->add_option("--origin", opt->origin,
                  "LAT,LON[,ALT_M] of ENU (0,0,0) for the maps, for nodes without an origin (their footfalls have no "
                  "lat/lon); footfalls with lat/lon keep theirs");
  cmd->add_option("--http", opt->http,
                  "Also serve the browser console (docs/console.md) at [HOST:]PORT (host default 127.0.0.1; port 0: "
                  "any free one); its address is the first line printed. Off loopback it needs a token (made up if "
                  "--http-token is not given)");
  cmd->add_option("--http-token", opt->http_token,
                  "With --http: every request of the page's API must carry this token (the printed address has it)");
  cmd->add_option("--leaflet-dir", opt->leaflet_dir, "With --http: where Leaflet is (Debian's libjs-leaflet)")
      ->default_str("/usr/share/javascript/leaflet");
  cmd->add_option("--config", opt->config,
                  "The deployment (YAML): its origin places the maps (unless --origin), its live.map_overlay image goes "
                  "under the browser console's tracks, its contexts are offered on the page")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--no-progress", opt->no_progress, "Never redraw in place: a block of lines every 5 s, as on a pipe");
  add_dds_options(cmd, opt->dds);
  cmd->callback([opt]() {
    if (opt->footfalls && !opt->json) throw CLI::ValidationError("--footfalls", "needs --json");
    if ((!opt->http_token.empty() || opt->leaflet_dir != "/usr/share/javascript/leaflet") && opt->http.empty())
      throw CLI::ValidationError("--http-token/--leaflet-dir", "needs --http");
    std::optional<RunConfig> deployment;
    if (!opt->config.empty()) deployment = load_run_config(opt->config);  // ConfigError: file, line, key
    std::optional<geo::LocalGeodeticFrame> origin;
    if (!opt->origin.empty()) {
      try {
        origin.emplace(geo::parse_geodetic_point(opt->origin));
      } catch (const std::invalid_argument& e) {
        throw CLI::ValidationError("--origin", e.what());
      }
    } else if (deployment && deployment->origin) {
      origin.emplace(*deployment->origin);
    }
    std::optional<web::WebConsoleOptions> http;
    if (!opt->http.empty()) http = web_options(*opt, origin, deployment);
    const bool maps = !opt->kml.empty() || !opt->geojson.empty();
    install_stop_handlers();
    live::TeamWatcherOptions wo;
    wo.dds = opt->dds;
    wo.silent_after_s = opt->silent_after_s;
    live::TeamWatcher watcher(wo);
    std::optional<web::TeamFeed> feed;
    std::unique_ptr<web::WebConsole> page;
    if (http) {
      feed.emplace();
      try {
        page = std::make_unique<web::WebConsole>(*http, watcher, *feed);
      } catch (const std::runtime_error& e) {
        throw CLI::ValidationError("--http", e.what());
      }
      // First line, flushed: scripts and tests read the address (with its port) from here;
      // on stderr with --json, whose stdout is one JSON document.
      std::FILE* to = opt->json ? stderr : stdout;
      std::fprintf(to, "pdrnav console: %s\n", page->url().c_str());
      std::fflush(to);
    }

    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    const bool in_place = !opt->no_progress && isatty(STDOUT_FILENO);
    const auto draw_period = std::chrono::seconds(in_place ? 1 : 5);
    TeamView view(opt->dds.domain, in_place);
    auto next_draw = start + (in_place ? std::chrono::seconds(0) : draw_period);
    auto next_map = start;
    std::set<std::string> unplaced;    // walkers left off the maps (warned once)
    std::uint64_t mapped_version = 0;  // version 0: nothing arrived, nothing to rewrite
    // A node met late (discovery can take a few seconds on a busy host) still gets a second to
    // hand over its tracks before --duration ends the console.
    std::optional<Clock::time_point> met;
    auto due = [&] {
      if (opt->duration_s <= 0.0) return false;
      const auto now = Clock::now();
      if (!met && watcher.matched_nodes() > 0) met = now;
      const bool elapsed = std::chrono::duration<double>(now - start).count() >= opt->duration_s;
      return elapsed && (!met || now - *met >= std::chrono::seconds(1));
    };
    while (!stop_requested() && !due()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const auto now = Clock::now();
      if (feed) feed->update(watcher);
      if (maps && now >= next_map && watcher.version() != mapped_version) {
        mapped_version = watcher.version();
        write_maps(*opt, watcher.snapshot(true), origin, unplaced);
        next_map = now + std::chrono::seconds(1);
      }
      if (!opt->json && now >= next_draw) {
        view.draw(watcher.snapshot(false));
        next_draw = now + draw_period;
      }
    }
    if (page) page->stop();  // the pages' streams end first: nothing is served from a closing watcher
    const auto walkers = watcher.snapshot(opt->footfalls || maps);
    // Always at the end: the files hold the whole track even if the last second changed nothing.
    if (maps) write_maps(*opt, walkers, origin, unplaced);
    if (opt->json) {
      print_json(*opt, walkers);
    } else {
      view.draw(walkers);
    }
  });
}

}  // namespace pdrnav::cli
