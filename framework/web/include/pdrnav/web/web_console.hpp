#pragma once
// The browser console's HTTP side (docs/console.md): serves the page and Leaflet, streams the
// TeamFeed as Server-Sent Events, turns the page's operator actions into DDS commands through
// the TeamWatcher (so they carry the console's DDS Security identity), and exports tracks.
// cpp-httplib runs it on its own threads; stop() (or the destructor) ends every stream.
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "pdrnav/geo/local_geodetic_frame.hpp"
#include "pdrnav/live/team_watcher.hpp"
#include "pdrnav/web/team_feed.hpp"

namespace httplib {
class Server;
}

namespace pdrnav::web {

struct MapOverlay {
  std::string image_file;
  // In the map's ENU metres around the origin: [[y_south, x_west], [y_north, x_east]].
  double y_south_m = 0, x_west_m = 0, y_north_m = 0, x_east_m = 0;
};

struct WebConsoleOptions {
  std::string host = "127.0.0.1";
  int port = 8080;     // 0: any free port (port() tells which)
  std::string token;   // "" none; required of every /api/ request otherwise
  std::string leaflet_dir = "/usr/share/javascript/leaflet";
  std::optional<geo::LocalGeodeticFrame> origin;  // places tracks without lat/lon for the exports
  std::optional<MapOverlay> overlay;
  std::vector<std::string> contexts = {"outdoor", "indoor", "tunnel"};
  bool secure = false;  // shown on the page
};

// "HOST:PORT", ":PORT" or "PORT" (host 127.0.0.1); throws std::invalid_argument.
std::pair<std::string, int> parse_http_address(const std::string& text);
// True for 127.0.0.0/8, ::1 and "localhost": no one else can reach it.
bool is_loopback_host(const std::string& host);
// 32 hex digits from the system's random source.
std::string make_token();
// The overlay of a deployment's live.map_overlay, in the ENU frame of `origin`.
MapOverlay overlay_in_frame(const std::string& image_file, const geo::GeodeticPoint& south_west,
                            const geo::GeodeticPoint& north_east, const geo::LocalGeodeticFrame& origin);

class WebConsole {
 public:
  // Binds and starts serving; throws std::runtime_error naming the address if it cannot bind,
  // or the Leaflet folder if it is missing.
  WebConsole(WebConsoleOptions options, live::TeamWatcher& watcher, TeamFeed& feed);
  ~WebConsole();
  WebConsole(const WebConsole&) = delete;
  WebConsole& operator=(const WebConsole&) = delete;

  int port() const { return port_; }
  // The address to open, with the token.
  std::string url() const;
  void stop();

 private:
  void add_routes();

  WebConsoleOptions options_;
  live::TeamWatcher& watcher_;
  TeamFeed& feed_;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  int port_ = 0;
};

}  // namespace pdrnav::web
