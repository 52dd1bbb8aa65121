// pdrnav.evaluate_gcp (the scoring of `pdrnav evaluate --gcp`), pdrnav.simulate (the walk
// simulator, in memory) and pdrnav.igrf (`pdrnav igrf`).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "bindings.hpp"
#include "pdrnav/eval/ground_truth.hpp"
#include "pdrnav/eval/report.hpp"
#include "pdrnav/eval/scoring.hpp"
#include "pdrnav/eval/track_file.hpp"
#include "pdrnav/geo/igrf_model.hpp"
#include "pdrnav/sim/scenario.hpp"
#include "pdrnav/sim/simulation_writer.hpp"
#include "pdrnav/sim/walk_simulator.hpp"

namespace pdrnav::python {

namespace {

using namespace pybind11::literals;

// A track CSV path, a Result, a Core, or a mapping with t, x, y, z, heading_deg arrays
// (Result.track, Core.track(), a pandas DataFrame).
std::vector<eval::TrackRow> track_rows(const py::object& track) {
  if (py::isinstance<py::str>(track) || py::hasattr(track, "__fspath__")) return eval::read_track_csv(fspath(track));
  py::object columns = py::hasattr(track, "track") ? track.attr("track") : track;
  if (PyCallable_Check(columns.ptr())) columns = columns();  // a Core: its track()
  const py::module_ np = py::module_::import("numpy");
  auto column = [&](const char* name) {
    return np.attr("asarray")(columns[name], "dtype"_a = "float64").cast<py::array_t<double>>();
  };
  const auto t = column("t"), x = column("x"), y = column("y"), z = column("z"), h = column("heading_deg");
  const py::ssize_t n = t.size();
  for (const auto* a : {&x, &y, &z, &h})
    if (a->size() != n) throw py::value_error("track: columns t, x, y, z, heading_deg must have the same length");
  std::vector<eval::TrackRow> rows(static_cast<std::size_t>(n));
  for (py::ssize_t i = 0; i < n; ++i) {
    auto& r = rows[static_cast<std::size_t>(i)];
    r.t = t.at(i);
    r.x = x.at(i);
    r.y = y.at(i);
    r.z = z.at(i);
    r.heading_deg = h.at(i);
  }
  return rows;
}

py::dict evaluate_gcp(const py::object& track, const py::object& gcp_file, const py::object& stride_times,
                      double match_tolerance_s) {
  const auto rows = track_rows(track);
  const std::string gcp = fspath(gcp_file);
  const auto truth = eval::read_gcp_ground_truth(
      gcp, eval::resolve_stride_times_path(gcp, stride_times.is_none() ? "" : fspath(stride_times)));
  eval::GcpOptions options;
  options.match_tolerance_s = match_tolerance_s;
  const eval::GcpScore score = eval::score_gcp(rows, truth, options);
  // The figures `pdrnav evaluate --gcp --json` prints, from the same function.
  py::dict d = py::module_::import("json").attr("loads")(eval::to_json(score));
  const auto n = static_cast<py::ssize_t>(score.per_stride.size());
  py::array_t<std::int64_t> stride(n), footfall(n);
  py::array_t<bool> missed(n);
  py::array_t<double> t(n), tx(n), ty(n), gx(n), gy(n), err(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto& s = score.per_stride[static_cast<std::size_t>(i)];
    stride.mutable_at(i) = s.stride;
    footfall.mutable_at(i) = s.footfall;
    missed.mutable_at(i) = s.missed;
    t.mutable_at(i) = s.t;
    tx.mutable_at(i) = s.track_x;
    ty.mutable_at(i) = s.track_y;
    gx.mutable_at(i) = s.truth_x;
    gy.mutable_at(i) = s.truth_y;
    err.mutable_at(i) = s.error_m;
  }
  py::dict per;
  per["stride"] = stride;
  per["t"] = t;
  per["missed"] = missed;
  per["footfall"] = footfall;
  per["track_x"] = tx;
  per["track_y"] = ty;
  per["truth_x"] = gx;
  per["truth_y"] = gy;
  per["error_m"] = err;
  d["per_stride"] = per;
  return d;
}

double compass_deg(double enu_yaw) {
  double h = std::fmod(90.0 - enu_yaw * 180.0 / std::numbers::pi, 360.0);
  if (h < 0) h += 360.0;
  return h >= 360.0 ? 0.0 : h;
}

// A vector's buffer as an array that owns it.
template <typename T>
py::array_t<T> owned(std::unique_ptr<std::vector<T>> v, std::vector<py::ssize_t> shape) {
  T* data = v->data();
  py::capsule owner(v.get(), [](void* p) { delete static_cast<std::vector<T>*>(p); });
  v.release();
  return py::array_t<T>(shape, data, owner);
}

py::dict simulate(const py::object& scenario, std::optional<std::uint64_t> seed, std::optional<double> rate_hz,
                  bool ideal, const py::object& igrf_coeffs, const std::optional<std::string>& sampling,
                  std::optional<double> dropouts_per_minute) {
  sim::SimulationOptions o;
  o.dropouts_per_minute = dropouts_per_minute;
  o.seed = seed;
  o.rate_hz = rate_hz;
  o.ideal = ideal;
  if (sampling) {
    o.sampling = sim::imu_sampling_from_name(*sampling);
    if (!o.sampling) throw py::value_error("sampling: expected 'point' or 'average', got '" + *sampling + "'");
  }
  if (!igrf_coeffs.is_none()) o.igrf_coefficients = fspath(igrf_coeffs);
  sim::WalkSimulator simulator(sim::Scenario::load(fspath(scenario)), o);
  // Filled without the GIL, then handed to NumPy as they are (no copy).
  auto samples = std::make_unique<std::vector<double>>();
  auto truth = std::make_unique<std::vector<double>>();  // t, x, y, z, heading_deg, stance per sample
  auto context = std::make_unique<std::vector<std::int32_t>>();
  {
    py::gil_scoped_release nogil;
    const auto n = simulator.sample_count();
    samples->reserve(n * 10);
    truth->reserve(n * 6);
    context->reserve(n);
    sim::SimSample s;
    while (simulator.next(s)) {
      const ImuSample& m = s.measured;
      if (!s.dropped)  // lost on the way (imu.dropouts): the truth keeps it
        samples->insert(samples->end(), {m.t, m.gyro.x(), m.gyro.y(), m.gyro.z(), m.accel.x(), m.accel.y(),
                                         m.accel.z(), m.mag.x(), m.mag.y(), m.mag.z()});
      truth->insert(truth->end(), {m.t, s.truth.p.x(), s.truth.p.y(), s.truth.p.z(), s.heading_deg, s.truth.stance ? 1.0 : 0.0});
      context->push_back(s.truth.context);
    }
  }
  const auto rows = static_cast<py::ssize_t>(context->size());
  const auto sample_rows = static_cast<py::ssize_t>(samples->size() / 10);
  const py::array_t<double> samples_a = owned(std::move(samples), {sample_rows, 10});
  const py::array_t<double> truth_a = owned(std::move(truth), {rows, 6});
  const py::array_t<std::int32_t> context_a = owned(std::move(context), {rows});

  const sim::Scenario& sc = simulator.scenario();
  std::vector<std::string> names = sc.contexts.empty() ? std::vector<std::string>{"outdoor"} : sc.contexts;
  const py::module_ np = py::module_::import("numpy");
  const py::object name_array = np.attr("array")(names, "dtype"_a = "str");
  auto column = [&](int c) { return truth_a[py::make_tuple(py::slice(0, rows, 1), c)]; };
  py::dict truth_d;
  truth_d["t"] = column(0);
  truth_d["x"] = column(1);
  truth_d["y"] = column(2);
  truth_d["z"] = column(3);
  truth_d["heading_deg"] = column(4);
  truth_d["stance"] = np.attr("asarray")(column(5), "dtype"_a = "bool");
  truth_d["context"] = name_array[context_a];

  // footfalls.csv's figures (the anomaly columns are in the files of `pdrnav simulate`).
  sim::SimulationSummary sum;
  const auto& steps = simulator.footsteps();
  const auto k = static_cast<py::ssize_t>(steps.size());
  py::array_t<double> ft(k), fx(k), fy(k), fz(k), fh(k);
  py::array_t<std::int32_t> fc(k);
  for (py::ssize_t i = 0; i < k; ++i) {
    const sim::Footstep& f = steps[static_cast<std::size_t>(i)];
    ft.mutable_at(i) = f.t_heel_off();
    fx.mutable_at(i) = f.p.x();
    fy.mutable_at(i) = f.p.y();
    fz.mutable_at(i) = f.p.z();
    fh.mutable_at(i) = compass_deg(f.yaw_lift);
    fc.mutable_at(i) = f.context;
    if (i > 0) {
      const sim::Footstep& prev = steps[static_cast<std::size_t>(i - 1)];
      sum.distance_m += (f.p - prev.p).head<2>().norm();
      sum.climb_m += std::max(0.0, f.p.z() - prev.p.z());
    }
  }
  sum.footfalls = steps.size();
  sum.samples = simulator.sample_count();
  sum.duration_s = static_cast<double>(sum.samples - 1) / simulator.rate_hz();
  sum.dropped_samples = sum.samples - static_cast<std::uint64_t>(sample_rows);
  py::dict footfalls;
  footfalls["t"] = ft;
  footfalls["x"] = fx;
  footfalls["y"] = fy;
  footfalls["z"] = fz;
  footfalls["heading_deg"] = fh;
  footfalls["context"] = name_array[fc];

  py::dict d;
  d["samples"] = samples_a;
  d["truth"] = truth_d;
  d["footfalls"] = footfalls;
  d["meta"] = py::module_::import("json").attr("loads")(sim::SimulationWriter::meta_json(simulator, sum));
  return d;
}

py::dict igrf(double lat_deg, double lon_deg, double alt_m, const py::object& date, const py::object& coeffs) {
  double year = 0.0;
  std::string iso;
  if (py::isinstance<py::str>(date)) {
    iso = date.cast<std::string>();
    year = geo::decimal_year_from_iso_date(iso);  // std::invalid_argument: ValueError
  } else {
    year = date.cast<double>();
  }
  const std::string path = geo::locate_igrf_coefficients(coeffs.is_none() ? "" : fspath(coeffs));
  const auto model = geo::IgrfModel::load(path);
  geo::MagneticField f;
  try {
    f = model.field_geodetic(lat_deg, lon_deg, alt_m, year);
  } catch (const std::out_of_range& e) {
    throw py::value_error(e.what());  // a date or latitude out of range is a bad value, not an index
  }
  py::dict d;
  d["north_nT"] = f.north_nT;
  d["east_nT"] = f.east_nT;
  d["down_nT"] = f.down_nT;
  d["horizontal_nT"] = f.horizontal_nT;
  d["total_nT"] = f.total_nT;
  d["declination_deg"] = f.declination_deg;
  d["inclination_deg"] = f.inclination_deg;
  d["decimal_year"] = year;
  d["model"] = "IGRF-14";
  d["coefficients"] = path;
  return d;
}

}  // namespace

void register_tools(py::module_& m) {
  m.def("evaluate_gcp", &evaluate_gcp, "track"_a, "gcp_file"_a, "stride_times"_a = py::none(),
        "match_tolerance_s"_a = eval::GcpOptions{}.match_tolerance_s,
        R"doc(Score a track against ground-control points, as `pdrnav evaluate --gcp`.

track: a track CSV path, a Result, a Core, or a dict with t, x, y, z, heading_deg arrays;
gcp_file: *_GCP.csv; stride_times: default the matching *_strideIndex_timestamp_gcpX_gcpY.csv.
Returns the dict `pdrnav evaluate --gcp --json` prints (mean_m, max_m, final_m, mean_pct,
max_pct, final_pct of the GCP distance, ...) plus per_stride, a dict of arrays.)doc");
  m.def("simulate", &simulate, "scenario"_a, "seed"_a = py::none(), py::kw_only(), "rate_hz"_a = py::none(),
        "ideal"_a = false, "igrf_coeffs"_a = py::none(), "sampling"_a = py::none(), "dropouts_per_minute"_a = py::none(),
        R"doc(Simulate a walk, in memory (what `pdrnav simulate` writes to files).

Returns a dict: samples, N x 10 [t, gyro xyz rad/s, accel xyz m/s^2, mag xyz uT] (the
measured sensor; Core.push takes it); truth, per sample (t, x, y, z, heading_deg, stance,
context); footfalls, per footstep (t, x, y, z, heading_deg, context); meta, meta.json.
dropouts_per_minute (as --dropouts): gaps in samples, as a radio link loses them; truth keeps
every sample.)doc");
  m.def("igrf", &igrf, "lat"_a, "lon"_a, "alt_m"_a, "date"_a, "coeffs"_a = py::none(),
        R"doc(IGRF-14 main field at a WGS84 point: lat, lon (deg), alt_m (above the ellipsoid),
date "YYYY-MM-DD" or a decimal year. Returns north_nT, east_nT, down_nT, horizontal_nT,
total_nT, declination_deg, inclination_deg, decimal_year, model, coefficients.)doc");
}

}  // namespace pdrnav::python
