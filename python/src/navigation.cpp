// pdrnav.run (the file replay, the CLI's own loop), pdrnav.Core (samples pushed from NumPy
// through the same WalkerNavigator) and pdrnav.read_imu.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <numbers>

#include "bindings.hpp"
#include "pdrnav/common/error.hpp"
#include "pdrnav/config/run_config.hpp"
#include "pdrnav/geo/site_field.hpp"
#include "pdrnav/io/imu_log_reader.hpp"
#include "pdrnav/io/sensor_profile_locator.hpp"
#include "pdrnav/pipeline/run_job.hpp"
#include "pdrnav/pipeline/walker_navigator.hpp"

namespace pdrnav::python {

namespace {

using namespace pybind11::literals;

constexpr double kDeg = 180.0 / std::numbers::pi;

// The deployment as `pdrnav run` builds it from --config, --sensor, --site and --origin.
RunRequest make_request(const py::handle& config, const py::handle& sensor, const py::handle& site,
                        const py::handle& origin) {
  RunRequest req;
  const std::string config_path = fspath(config);
  req.config = load_run_config(config_path);
  if (!site.is_none()) req.config.site = geo::parse_site(site.cast<std::string>());
  if (!origin.is_none()) req.config.origin = geo::parse_geodetic_point(origin.cast<std::string>());
  const std::string name = sensor.is_none() ? req.config.sensor_profile : fspath(sensor);
  req.profile = load_sensor_profile(name, config_path);
  return req;
}

py::dict summary_dict(const RunRequest& req, const RunSummary& s) {
  return py::module_::import("json").attr("loads")(run_summary_json(req, s));
}

// What Core.push returns per footfall: a copy of the track point, read-only.
struct FootfallView {
  TrackPoint p;
};

struct Result {
  py::dict track;
  py::dict summary;
};

// One walker fed from NumPy. The GIL is released while the samples are navigated, so the
// mutex keeps two Python threads from pushing into the same navigator at once.
class Core {
 public:
  Core(const py::object& config, const py::object& sensor, const py::object& site, std::optional<double> rate_hz,
       const std::string& context)
      : request_(make_request(config, sensor, site, py::none())), rate_hz_(rate_hz) {
    if (rate_hz_ && !(std::isfinite(*rate_hz_) && *rate_hz_ > 0.0)) throw py::value_error("rate_hz must be positive");
    request_.input = "<samples>";
    request_.context_timeline = context;
    walker_ = std::make_unique<WalkerNavigator>(
        WalkerOptions{request_.config, request_.profile, context, {}, false, ""});
  }

  py::list push(const py::array_t<double, py::array::c_style | py::array::forcecast>& samples) {
    if (samples.ndim() != 2) throw py::value_error("samples must be a 2-D array, one row per sample");
    const py::ssize_t cols = samples.shape(1);
    const py::ssize_t timed_cols = rate_hz_ ? 0 : 1;
    if (cols != 6 + timed_cols && cols != 9 + timed_cols)
      throw py::value_error(rate_hz_ ? "samples must have 6 columns (gyro xyz, accel xyz) or 9 (+ mag xyz) with rate_hz"
                                     : "samples must have 7 columns (t, gyro xyz, accel xyz) or 10 (+ mag xyz); "
                                       "without t, give the Core a rate_hz");
    const auto a = samples.unchecked<2>();
    std::vector<TrackPoint> fresh;
    {
      py::gil_scoped_release nogil;
      std::lock_guard<std::mutex> lock(mutex_);
      const auto t0 = std::chrono::steady_clock::now();
      const py::ssize_t o = timed_cols;
      const bool mag = cols == 9 + timed_cols;
      ImuSample s;
      for (py::ssize_t i = 0; i < a.shape(0); ++i) {
        s.t = rate_hz_ ? static_cast<double>(rows_) / *rate_hz_ : a(i, 0);
        s.gyro = {a(i, o), a(i, o + 1), a(i, o + 2)};
        s.accel = {a(i, o + 3), a(i, o + 4), a(i, o + 5)};
        if (mag) {
          s.mag = {a(i, o + 6), a(i, o + 7), a(i, o + 8)};
          // NaN marks a row without a field (read_imu writes it for a log without one).
          s.has_mag = s.mag.allFinite();
        }
        ++rows_;
        try {
          if (const TrackPoint* p = walker_->push(s)) fresh.push_back(*p);
        } catch (const SampleTimeError& e) {
          // Line = the sample's 1-based row in everything pushed, as the reader gives a log's line.
          points_.insert(points_.end(), fresh.begin(), fresh.end());  // the rows before it count
          throw InputError(request_.input, rows_, e.what());
        }
      }
      points_.insert(points_.end(), fresh.begin(), fresh.end());
      wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    return footfall_list(fresh);
  }

  py::list finish() {
    std::vector<TrackPoint> fresh;
    {
      py::gil_scoped_release nogil;
      std::lock_guard<std::mutex> lock(mutex_);
      if (const TrackPoint* p = walker_->finish()) fresh.push_back(*p);
      points_.insert(points_.end(), fresh.begin(), fresh.end());
    }
    return footfall_list(fresh);
  }

  // With the GIL held: a pushing thread never waits for the GIL while it holds the mutex.
  py::dict track() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return track_arrays(points_, request_.config.origin);
  }

  py::dict summary() const {
    std::lock_guard<std::mutex> lock(mutex_);
    RunSummary s = walker_->summary();
    s.wall_s = wall_s_;
    s.samples_per_s = wall_s_ > 0 ? static_cast<double>(rows_) / wall_s_ : 0.0;
    s.warnings = run_warnings(request_, s);
    return summary_dict(request_, s);
  }

  std::uint64_t samples() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return rows_;
  }
  std::size_t footfalls() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return points_.size();
  }

 private:
  static py::list footfall_list(const std::vector<TrackPoint>& points) {
    py::list out;
    for (const TrackPoint& p : points) out.append(FootfallView{p});
    return out;
  }

  RunRequest request_;
  std::optional<double> rate_hz_;
  std::unique_ptr<WalkerNavigator> walker_;
  std::vector<TrackPoint> points_;
  std::uint64_t rows_ = 0;
  double wall_s_ = 0.0;
  mutable std::mutex mutex_;
};

Result run(const py::object& config, const py::object& input, const py::object& sensor, const py::object& site,
           const py::object& origin, const std::string& context, bool skip_bad_rows, bool verbose) {
  RunRequest req = make_request(config, sensor, site, origin);
  if (skip_bad_rows) req.config.skip_bad_rows = true;
  req.input = fspath(input);
  req.context_timeline = context;
  req.verbose = verbose;
  std::vector<TrackPoint> points;
  req.on_point = [&points](const TrackPoint& p) { points.push_back(p); };
  // Ctrl-C in a notebook: the loop runs without the GIL, so look for a signal now and then
  // (the reader calls this every 65536 rows of a file).
  req.progress = [](double) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  };
  RunSummary s;
  {
    py::gil_scoped_release nogil;
    s = run_pipeline(req);
  }
  // As the CLI: nothing to navigate on is a failed run, not an empty success.
  if (s.found_no_stance())
    throw std::runtime_error(req.input + ": no stance found in " + std::to_string(s.samples) +
                             " samples: the sensor was never still, nothing tracked");
  return Result{track_arrays(points, req.config.origin), summary_dict(req, s)};
}

// An IMU log through the reader and its sensor profile: the canonical samples the core sees.
py::array_t<double> read_imu(const py::object& input, const py::object& sensor, const py::object& config,
                             bool skip_bad_rows) {
  SensorProfile profile = SensorProfile::canonical();
  ImuLogReaderOptions options;
  options.skip_bad_rows = skip_bad_rows;
  std::string config_path;
  if (!config.is_none()) {
    config_path = fspath(config);
    const RunConfig rc = load_run_config(config_path);
    options.skip_bad_rows = skip_bad_rows || rc.skip_bad_rows;
    if (sensor.is_none()) profile = load_sensor_profile(rc.sensor_profile, config_path);
  }
  if (!sensor.is_none()) profile = load_sensor_profile(fspath(sensor), config_path);
  const std::string path = fspath(input);
  auto rows = std::make_unique<std::vector<double>>();
  {
    py::gil_scoped_release nogil;
    ImuLogReader reader(path, profile, options);
    ImuSample s;
    const double nan = std::nan("");
    while (reader.next(s)) {
      rows->insert(rows->end(), {s.t, s.gyro.x(), s.gyro.y(), s.gyro.z(), s.accel.x(), s.accel.y(), s.accel.z()});
      if (s.has_mag)
        rows->insert(rows->end(), {s.mag.x(), s.mag.y(), s.mag.z()});
      else
        rows->insert(rows->end(), {nan, nan, nan});
    }
  }
  const py::ssize_t n = static_cast<py::ssize_t>(rows->size() / 10);
  // The vector's buffer becomes the array's: no copy.
  double* data = rows->data();
  py::capsule owner(rows.get(), [](void* p) { delete static_cast<std::vector<double>*>(p); });
  rows.release();
  return py::array_t<double>({n, py::ssize_t(10)}, data, owner);
}

}  // namespace

py::dict track_arrays(const std::vector<TrackPoint>& points, const std::optional<geo::GeodeticPoint>& origin) {
  const auto n = static_cast<py::ssize_t>(points.size());
  py::dict d;
  auto column = [&](const char* name, auto value) {
    py::array_t<double> a(n);
    auto w = a.mutable_unchecked<1>();
    for (py::ssize_t i = 0; i < n; ++i) w(i) = value(points[static_cast<std::size_t>(i)]);
    d[name] = a;
  };
  py::array_t<std::int64_t> index(n);
  for (py::ssize_t i = 0; i < n; ++i) index.mutable_at(i) = static_cast<std::int64_t>(points[static_cast<std::size_t>(i)].index);
  d["index"] = index;
  // The order and units of the track CSV's columns (step_m and sigma_xy_m spelt out here).
  column("t", [](const TrackPoint& p) { return p.t; });
  column("x", [](const TrackPoint& p) { return p.position.x(); });
  column("y", [](const TrackPoint& p) { return p.position.y(); });
  column("z", [](const TrackPoint& p) { return p.position.z(); });
  column("heading_deg", [](const TrackPoint& p) { return p.heading_rad * kDeg; });
  column("vx", [](const TrackPoint& p) { return p.velocity.x(); });
  column("vy", [](const TrackPoint& p) { return p.velocity.y(); });
  column("vz", [](const TrackPoint& p) { return p.velocity.z(); });
  column("roll_deg", [](const TrackPoint& p) { return p.roll_rad * kDeg; });
  column("pitch_deg", [](const TrackPoint& p) { return p.pitch_rad * kDeg; });
  column("step_length_m", [](const TrackPoint& p) { return p.step_length_m; });
  column("sigma_horizontal_m", [](const TrackPoint& p) { return p.sigma_horizontal_m; });
  column("sigma_heading_deg", [](const TrackPoint& p) { return p.sigma_heading_rad * kDeg; });
  column("pdr_heading_deg", [](const TrackPoint& p) { return p.pdr_heading_rad * kDeg; });
  py::list source, context;
  for (const TrackPoint& p : points) {
    source.append(p.source);
    context.append(p.context);
  }
  const py::module_ np = py::module_::import("numpy");
  d["source"] = np.attr("array")(source, "dtype"_a = "str");
  d["context"] = np.attr("array")(context, "dtype"_a = "str");
  column("rolling_height_m", [](const TrackPoint& p) { return p.rolling_height_m; });
  column("sensor_heading_deg", [](const TrackPoint& p) { return p.sensor_heading_rad * kDeg; });
  column("mount_yaw_deg", [](const TrackPoint& p) { return p.mount_yaw_rad * kDeg; });
  if (origin) {
    const geo::LocalGeodeticFrame frame(*origin);
    std::vector<geo::GeodeticPoint> g;
    g.reserve(points.size());
    for (const TrackPoint& p : points) g.push_back(frame.to_geodetic(p.position));
    std::size_t i = 0;
    column("lat_deg", [&](const TrackPoint&) { return g[i++].lat_deg; });
    i = 0;
    column("lon_deg", [&](const TrackPoint&) { return g[i++].lon_deg; });
    i = 0;
    column("alt_m", [&](const TrackPoint&) { return g[i++].alt_m; });
  }
  return d;
}

void register_navigation(py::module_& m) {
  py::class_<Result>(m, "Result", "What run() returns: .track (dict of NumPy arrays, one entry per footfall) and "
                                  ".summary (dict: the keys of `pdrnav run --json`)")
      .def_readonly("track", &Result::track)
      .def_readonly("summary", &Result::summary)
      .def("__repr__", [](const Result& r) {
        return "<pdrnav.Result: " + py::str(r.summary["footfalls"]).cast<std::string>() + " footfalls, " +
               py::str(py::module_::import("builtins").attr("round")(r.summary["distance_m"], 1)).cast<std::string>() +
               " m>";
      });

  py::class_<FootfallView>(m, "Footfall", "One track point, as Core.push() and Core.finish() return them")
      .def_property_readonly("index", [](const FootfallView& f) { return f.p.index; })
      .def_property_readonly("t", [](const FootfallView& f) { return f.p.t; }, "s")
      .def_property_readonly("x", [](const FootfallView& f) { return f.p.position.x(); }, "east, m")
      .def_property_readonly("y", [](const FootfallView& f) { return f.p.position.y(); }, "north, m")
      .def_property_readonly("z", [](const FootfallView& f) { return f.p.position.z(); }, "up, m")
      .def_property_readonly("heading_deg", [](const FootfallView& f) { return f.p.heading_rad * kDeg; },
                             "walking direction, compass (clockwise from north)")
      .def_property_readonly("step", [](const FootfallView& f) { return f.p.step_length_m; }, "horizontal step length, m")
      .def_property_readonly("step_length_m", [](const FootfallView& f) { return f.p.step_length_m; })
      .def_property_readonly("sigma_horizontal_m", [](const FootfallView& f) { return f.p.sigma_horizontal_m; })
      .def_property_readonly("pdr_heading_deg", [](const FootfallView& f) { return f.p.pdr_heading_rad * kDeg; })
      .def_property_readonly("source", [](const FootfallView& f) { return f.p.source; }, "what set the heading")
      .def_property_readonly("context", [](const FootfallView& f) { return f.p.context; })
      .def("__repr__", [](const FootfallView& f) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "<pdrnav.Footfall %llu t=%.3f x=%.3f y=%.3f z=%.3f heading=%.1f>",
                      static_cast<unsigned long long>(f.p.index), f.p.t, f.p.position.x(), f.p.position.y(),
                      f.p.position.z(), f.p.heading_rad * kDeg);
        return std::string(buf);
      });

  m.def("run", &run, "config"_a, "input"_a, "sensor"_a = py::none(), "site"_a = py::none(), py::kw_only(),
        "origin"_a = py::none(), "context"_a = "", "skip_bad_rows"_a = false, "verbose"_a = false,
        R"doc(Replay an IMU log through the pipeline, as `pdrnav run` does (same loop, same rows).

config: deployment YAML; input: IMU log (.csv or .csv.gz); sensor: profile name or path
(default: the config's input.sensor); site: "LAT,LON,ALT_M,YYYY-MM-DD" (overrides the
config's); origin: "LAT,LON[,ALT_M]" (adds lat_deg, lon_deg, alt_m to the track); context:
a timeline "0:outdoor,600:indoor". The GIL is released while it runs.
Returns a Result: .track, a dict of NumPy arrays (t, x, y, z, heading_deg, ..., source,
context; docs/python.md), and .summary, the dict `pdrnav run --json` prints.
Raises InputError / ConfigError (ValueError) with the CLI's "FILE:LINE: what" message.)doc");

  py::class_<Core>(m, "Core", R"doc(One walker's navigation fed from NumPy: core, heading aids and context, track.

Core(config, sensor=None, site=None, rate_hz=None, context="")
push(samples) takes a float64 array, one row per sample, in canonical units and body FLU
(what the core sees after a sensor profile; read_imu() gives this from a log):
  [t, gyro_x, gyro_y, gyro_z, accel_x, accel_y, accel_z]            (N x 7)
  [t, gyro xyz, accel xyz, mag_x, mag_y, mag_z]                     (N x 10)
t in s, gyro in rad/s, specific force in m/s^2, mag in uT (NaN: no field in that row).
With rate_hz, the rows have no t column (N x 6 or N x 9) and t = k / rate_hz for the k-th
sample pushed. The sensor profile gives the ranges and mount yaw only (no column mapping).
The buffer is read in place (a copy only if the array is not C-contiguous float64).)doc")
      .def(py::init<const py::object&, const py::object&, const py::object&, std::optional<double>, const std::string&>(),
           "config"_a, "sensor"_a = py::none(), "site"_a = py::none(), "rate_hz"_a = py::none(), "context"_a = "")
      .def("push", &Core::push, "samples"_a,
           "Navigate a batch: float64 rows [t, gyro xyz rad/s, accel xyz m/s^2(, mag xyz uT)], N x 7 or 10; "
           "N x 6 or 9 without t when the Core has a rate_hz. Returns the footfalls it closed (list of "
           "Footfall). Raises InputError ('<samples>:ROW: ...') on timestamps the core cannot take.")
      .def("finish", &Core::finish, "End of input: the footfall of a stance still open, if any (list).")
      .def("track", &Core::track, "Every footfall so far as run()'s Result.track (dict of NumPy arrays).")
      .def("summary", &Core::summary, "The summary so far: the keys of run()'s Result.summary.")
      .def_property_readonly("samples", &Core::samples)
      .def_property_readonly("footfalls", &Core::footfalls);

  m.def("read_imu", &read_imu, "input"_a, "sensor"_a = py::none(), "config"_a = py::none(), "skip_bad_rows"_a = false,
        R"doc(Read an IMU log through its sensor profile: an N x 10 float64 array
[t, gyro xyz (rad/s), accel xyz (m/s^2), mag xyz (uT; NaN without a magnetometer)] in body
FLU, the samples run() navigates (Core.push takes it as is). sensor: profile name or path;
config: take input.sensor and input.skip_bad_rows from this deployment.)doc");
}

}  // namespace pdrnav::python
