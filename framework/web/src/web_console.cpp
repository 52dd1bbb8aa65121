#include "pdrnav/web/web_console.hpp"

#include <httplib.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

#include "pdrnav/common/json_writer.hpp"
#include "pdrnav/export/geojson_track_exporter.hpp"
#include "pdrnav/export/gpx_track_exporter.hpp"
#include "pdrnav/export/kml_track_exporter.hpp"
#include "pdrnav/live/team_tracks.hpp"
#include "pdrnav/version.hpp"
#include "pdrnav/web/console_command.hpp"
#include "pdrnav_web_assets.hpp"

namespace pdrnav::web {

namespace {

void reply_json(httplib::Response& res, int status, const std::string& json) {
  res.status = status;
  res.set_content(json, "application/json");
}

void reply_error(httplib::Response& res, int status, const std::string& message) {
  JsonWriter w;
  w.begin_object().field("error", message).end_object();
  reply_json(res, status, w.str());
}

// Same length and every byte compared: the answer's timing says nothing about the token.
bool same_token(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

std::string image_type(const std::string& file) {
  std::string ext = file.substr(file.find_last_of('.') + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == "png") return "image/png";
  if (ext == "jpg" || ext == "jpeg") return "image/jpeg";
  if (ext == "gif") return "image/gif";
  if (ext == "webp") return "image/webp";
  if (ext == "svg") return "image/svg+xml";
  return "application/octet-stream";
}

std::vector<std::string> split_names(const std::string& list) {
  std::vector<std::string> names;
  std::stringstream in(list);
  for (std::string name; std::getline(in, name, ',');)
    if (!name.empty()) names.push_back(name);
  return names;
}

}  // namespace

std::pair<std::string, int> parse_http_address(const std::string& text) {
  const auto colon = text.rfind(':');
  std::string host = colon == std::string::npos ? "" : text.substr(0, colon);
  const std::string port_text = colon == std::string::npos ? text : text.substr(colon + 1);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  if (host.empty()) host = "127.0.0.1";
  std::size_t used = 0;
  int port = -1;
  try {
    port = std::stoi(port_text, &used);
  } catch (const std::exception&) {
  }
  if (port_text.empty() || used != port_text.size() || port < 0 || port > 65535)
    throw std::invalid_argument("'" + text + "': expected [HOST:]PORT with PORT 0..65535 (0: any free port)");
  return {host, port};
}

bool is_loopback_host(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

std::string make_token() {
  std::random_device random;  // the system's entropy source (getrandom)
  std::string t;
  char buf[9];
  for (int i = 0; i < 4; ++i) {
    std::snprintf(buf, sizeof buf, "%08x", static_cast<unsigned>(random()));
    t += buf;
  }
  return t;
}

MapOverlay overlay_in_frame(const std::string& image_file, const geo::GeodeticPoint& south_west,
                            const geo::GeodeticPoint& north_east, const geo::LocalGeodeticFrame& origin) {
  const Eigen::Vector3d sw = origin.to_enu({south_west.lat_deg, south_west.lon_deg, origin.origin().alt_m});
  const Eigen::Vector3d ne = origin.to_enu({north_east.lat_deg, north_east.lon_deg, origin.origin().alt_m});
  return {image_file, sw.y(), sw.x(), ne.y(), ne.x()};
}

WebConsole::WebConsole(WebConsoleOptions options, live::TeamWatcher& watcher, TeamFeed& feed)
    : options_(std::move(options)), watcher_(watcher), feed_(feed), server_(std::make_unique<httplib::Server>()) {
  // Each open page holds one thread for its event stream; a command centre has a handful.
  server_->new_task_queue = [] { return new httplib::ThreadPool(32); };
  server_->set_payload_max_length(64 * 1024);  // a command is a few dozen bytes
  if (!server_->set_mount_point("/leaflet", options_.leaflet_dir))
    throw std::runtime_error("Leaflet not found in " + options_.leaflet_dir +
                             " (install Debian's libjs-leaflet, or give --leaflet-dir)");
  add_routes();
  port_ = options_.port == 0 ? server_->bind_to_any_port(options_.host)
                             : (server_->bind_to_port(options_.host, options_.port) ? options_.port : -1);
  if (port_ <= 0)
    throw std::runtime_error("cannot listen on " + options_.host + ":" + std::to_string(options_.port) +
                             " (in use, or not an address of this machine)");
  thread_ = std::thread([this] { server_->listen_after_bind(); });
}

WebConsole::~WebConsole() { stop(); }

void WebConsole::stop() {
  feed_.close();  // ends every event stream, so the server's threads can finish
  if (server_) server_->stop();
  if (thread_.joinable()) thread_.join();
}

std::string WebConsole::url() const {
  const bool v6 = options_.host.find(':') != std::string::npos;
  std::string host = v6 ? "[" + options_.host + "]" : options_.host;
  if (options_.host == "0.0.0.0" || options_.host == "::") host = "HOST";  // any of this machine's addresses
  return "http://" + host + ":" + std::to_string(port_) + "/" + (options_.token.empty() ? "" : "?token=" + options_.token);
}

void WebConsole::add_routes() {
  httplib::Server& s = *server_;
  s.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (options_.token.empty() || req.path.rfind("/api/", 0) != 0) return httplib::Server::HandlerResponse::Unhandled;
    std::string given = req.get_param_value("token");
    const std::string auth = req.get_header_value("Authorization");
    if (auth.rfind("Bearer ", 0) == 0) given = auth.substr(7);
    if (same_token(given, options_.token)) return httplib::Server::HandlerResponse::Unhandled;
    reply_error(res, 401, "this console needs its token: open the address it printed (…/?token=…)");
    return httplib::Server::HandlerResponse::Handled;
  });

  for (std::size_t i = 0; i < kPageAssetCount; ++i) {
    const PageAsset& a = kPageAssets[i];
    auto serve = [&a](const httplib::Request&, httplib::Response& res) {
      res.set_header("Cache-Control", "no-cache");
      res.set_content(a.body.data(), a.body.size(), a.type);
    };
    s.Get(a.path, serve);
    if (std::string(a.path) == "/index.html") s.Get("/", serve);
  }

  s.Get("/api/config", [this](const httplib::Request&, httplib::Response& res) {
    JsonWriter w;
    w.begin_object().field("version", kVersion).field("domain", watcher_.domain());
    w.field("secure", options_.secure).field("silent_after_s", watcher_.silent_after_s());
    w.key("contexts").begin_array();
    for (const auto& c : options_.contexts) w.value(c);
    w.end_array().key("origin");
    if (options_.origin) {
      const auto& o = options_.origin->origin();
      w.begin_object().field("lat_deg", o.lat_deg).field("lon_deg", o.lon_deg).field("alt_m", o.alt_m).end_object();
    } else {
      w.null();
    }
    w.key("overlay");
    if (options_.overlay) {
      const MapOverlay& m = *options_.overlay;
      w.begin_object().field("url", "/api/overlay").key("bounds").begin_array();
      w.begin_array().value(m.y_south_m).value(m.x_west_m).end_array();
      w.begin_array().value(m.y_north_m).value(m.x_east_m).end_array();
      w.end_array().end_object();
    } else {
      w.null();
    }
    w.end_object();
    reply_json(res, 200, w.str());
  });

  s.Get("/api/overlay", [this](const httplib::Request&, httplib::Response& res) {
    if (!options_.overlay) return reply_error(res, 404, "the deployment has no live.map_overlay");
    std::ifstream in(options_.overlay->image_file, std::ios::binary);
    std::ostringstream body;
    body << in.rdbuf();
    if (!in) return reply_error(res, 500, "cannot read " + options_.overlay->image_file);
    res.set_content(body.str(), image_type(options_.overlay->image_file));
  });

  s.Get("/api/events", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-cache");
    res.set_header("X-Accel-Buffering", "no");  // a reverse proxy must not hold events back
    struct Stream {
      bool started = false;
      std::uint64_t seq = 0;
      std::chrono::steady_clock::time_point last_write = std::chrono::steady_clock::now();
    };
    auto stream = std::make_shared<Stream>();
    res.set_chunked_content_provider("text/event-stream", [this, stream](std::size_t, httplib::DataSink& sink) {
      std::string out;
      if (!stream->started) {
        out = feed_.snapshot(stream->seq);
        stream->started = true;
      } else {
        switch (feed_.wait(stream->seq, out, std::chrono::milliseconds(500))) {
          case TeamFeed::Wait::closed:
            sink.done();
            return false;
          case TeamFeed::Wait::behind:
            out = feed_.snapshot(stream->seq);  // a whole picture again: the page replaces everything
            break;
          case TeamFeed::Wait::timeout:
            if (std::chrono::steady_clock::now() - stream->last_write >= std::chrono::seconds(10)) out = ": ping\n\n";
            break;
          case TeamFeed::Wait::events:
            break;
        }
      }
      if (out.empty()) return sink.is_writable();
      stream->last_write = std::chrono::steady_clock::now();
      return sink.write(out.data(), out.size());
    });
  });

  s.Post("/api/command", [this](const httplib::Request& req, httplib::Response& res) {
    live::Command c;
    try {
      c = console_command(req.body, [this](const std::string& walker) { return feed_.last_z(walker); });
    } catch (const std::invalid_argument& e) {
      return reply_error(res, 400, e.what());
    }
    try {
      const std::uint64_t id = watcher_.send(c);
      JsonWriter w;
      w.begin_object().field("id", id).field("nodes", watcher_.matched_nodes()).end_object();
      reply_json(res, 200, w.str());
    } catch (const std::exception& e) {
      reply_error(res, 503, e.what());
    }
  });

  s.Get(R"(/api/export\.(kml|geojson|gpx))", [this](const httplib::Request& req, httplib::Response& res) {
    const std::string format = req.matches[1];
    std::vector<live::WalkerView> walkers = watcher_.snapshot(true);
    if (req.has_param("walkers")) {
      const auto wanted = split_names(req.get_param_value("walkers"));
      const std::set<std::string> keep(wanted.begin(), wanted.end());
      std::erase_if(walkers, [&keep](const live::WalkerView& v) { return !keep.count(v.name); });
    }
    std::vector<std::string> unplaced;
    const auto tracks = live::geodetic_tracks(walkers, options_.origin, unplaced);
    if (!unplaced.empty()) {
      std::string names;
      for (const auto& n : unplaced) names += (names.empty() ? "" : ", ") + n;
      return reply_error(res, 409,
                         "cannot place " + names +
                             " on the Earth: its node has no origin; start the console with --origin LAT,LON or "
                             "--config with the deployment's origin");
    }
    if (tracks.empty()) return reply_error(res, 409, "no track to export yet");
    std::string body, type;
    if (format == "kml") {
      body = KmlTrackExporter().document(tracks, "pdrnav console");
      type = "application/vnd.google-earth.kml+xml";
    } else if (format == "geojson") {
      body = GeoJsonTrackExporter().document(tracks);
      type = "application/geo+json";
    } else {
      body = GpxTrackExporter().document(tracks, "pdrnav console");
      type = "application/gpx+xml";
    }
    res.set_header("Content-Disposition", "attachment; filename=\"pdrnav-tracks." + format + "\"");
    res.set_content(body, type);
  });
}

}  // namespace pdrnav::web
