// pdrnav calibrate: offline magnetometer calibration (paper section 3) from a log's footfalls.
// The PDR core gives each footfall's stance-mean field and accelerometer tilt; the body-frame
// points are fitted (as the magnetometer module does in the background: the correction is
// applied before levelling, where hard and soft iron live), gated, and the calibration is
// written only if accepted.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <Eigen/Eigenvalues>

#include "commands.hpp"
#include "pdrnav/common/json_provenance.hpp"
#include "pdrnav/io/imu_log_reader.hpp"
#include "pdrnav/io/output_guard.hpp"
#include "pdrnav/io/sensor_profile_locator.hpp"
#include "pdrnav/magnetometer/calibration_gates.hpp"
#include "pdrnav/magnetometer/calibration_store.hpp"
#include "pdrnav/magnetometer/magnetometer_calibration.hpp"
#include "pdrnav/pipeline/run_job.hpp"
#include "progress_bar.hpp"

namespace pdrnav::cli {

namespace {

namespace mag = pdrnav::magnetometer;
constexpr double kDeg = std::numbers::pi / 180.0;

struct CalibrateOptions {
  std::string input, sensor, config, output, plot;
  double from = -std::numeric_limits<double>::infinity();
  double to = std::numeric_limits<double>::infinity();
  // One point per footfall (~1 Hz): a 16-s calibration circle gives ~14, far below the
  // library's 50 (meant for sample-rate data), and a stride turns ~26 deg on such a circle.
  std::size_t min_points = 12;
  double max_gap_deg = 45.0;
  bool json = false, no_progress = false;
};

struct Point {
  double t = 0.0;
  Eigen::Vector3d body = Eigen::Vector3d::Zero();  // stance-mean field, body frame, uT
  mag::Tilt tilt;                                  // accelerometer roll/pitch
};

std::vector<Point> collect(const CalibrateOptions& o, const SensorProfile& profile, const RunConfig& config) {
  ImuLogReader reader(o.input, profile);
  PdrCore core(effective_pdr_parameters(config, profile));
  ProgressBar bar("pdrnav calibrate", !o.no_progress);
  const double total = static_cast<double>(std::max<std::uint64_t>(reader.bytes_total(), 1));
  std::vector<Point> points;
  std::uint64_t n = 0, with_mag = 0, footfalls = 0;
  auto take = [&](const Footfall& f) {
    ++footfalls;
    if (f.has_mag && f.t >= o.from && f.t <= o.to)
      points.push_back({f.t, f.mean_mag, {f.accel_roll_rad, f.accel_pitch_rad}});
  };
  ImuSample s;
  while (reader.next(s)) {
    ++n;
    with_mag += s.has_mag;
    if (core.push(s)) take(core.footfall());
    if ((n & 0xFFFF) == 0 && reader.bytes_total() > 0)  // a stream has no size: no bar
      bar.update(static_cast<double>(reader.bytes_consumed()) / total);
  }
  if (core.finish()) take(core.footfall());
  bar.done();
  if (with_mag == 0) throw std::runtime_error(o.input + ": no magnetometer in the log (no mx,my,mz columns)");
  if (points.size() < 5)
    throw std::runtime_error(o.input + ": " + std::to_string(points.size()) + " footfalls with a magnetometer reading" +
                             (std::isfinite(o.from) || std::isfinite(o.to) ? " in the time window" : "") + " (of " +
                             std::to_string(footfalls) + "), need at least 5");
  return points;
}

// ---- plot (paper Figure 4) ------------------------------------------------------------

// Huber weight 1 -> blue, 0 -> red.
std::string weight_colour(double w) {
  w = std::clamp(w, 0.0, 1.0);
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(220 * (1 - w) + 30 * w), static_cast<int>(40 + 60 * w),
                static_cast<int>(40 * (1 - w) + 220 * w));
  return buf;
}

double nice_step(double span) {
  const double raw = span / 6.0, p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (raw <= m * p) return m * p;
  return 10.0 * p;
}

void write_plot(const std::string& path, const std::vector<Eigen::Vector2d>& raw, const mag::CalibrationResult& r) {
  const mag::MagnetometerCalibration& c = r.calibration;
  std::vector<Eigen::Vector2d> corrected;
  for (const auto& p : raw) corrected.push_back(c.soft_iron_correction * (p - c.hard_iron_uT));
  // The fitted ellipse (p - c)^T M (p - c) = 1 and the corrected circle.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(r.ellipse.ellipse.M);
  std::vector<Eigen::Vector2d> ellipse, circle;
  for (int i = 0; i <= 180; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 180.0;
    const Eigen::Vector2d u(std::cos(a), std::sin(a));
    ellipse.push_back(r.ellipse.ellipse.centre_uT +
                      es.eigenvectors() * es.eigenvalues().cwiseSqrt().cwiseInverse().cwiseProduct(u));
    circle.push_back(c.field_radius_uT * u);
  }
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
  using Set = const std::vector<Eigen::Vector2d>*;
  for (Set set : std::initializer_list<Set>{&raw, &corrected, &ellipse, &circle})
    for (const auto& p : *set) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  // Equal scales on both axes, so a circle looks like one.
  const double span = 1.1 * std::max(hi.x() - lo.x(), hi.y() - lo.y());
  const Eigen::Vector2d mid = 0.5 * (lo + hi);
  lo = mid.array() - span / 2;
  const double step = nice_step(span);
  const double X0 = 70, Y0 = 50, S = 500;  // plot box origin (px) and size
  auto X = [&](double x) { return X0 + S * (x - lo.x()) / span; };
  auto Y = [&](double y) { return Y0 + S * (1.0 - (y - lo.y()) / span); };
  std::string svg;
  auto add = [&svg](const char* fmt, auto... args) {
    char buf[512];
    std::snprintf(buf, sizeof buf, fmt, args...);
    svg += buf;
  };
  add("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"760\" height=\"620\" viewBox=\"0 0 760 620\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"760\" height=\"620\" fill=\"white\"/>\n");
  add("<text x=\"%g\" y=\"28\" font-size=\"16\" text-anchor=\"middle\">Magnetometer calibration: %zu footfalls, "
      "radius %.1f uT, residual %.2f uT RMS</text>\n",
      X0 + S / 2, raw.size(), c.field_radius_uT, c.stats.ellipse_rms_uT);
  add("<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"none\" stroke=\"black\"/>\n", X0, Y0, S, S);
  for (double v = std::ceil(lo.x() / step) * step; v <= lo.x() + span; v += step)
    add("<line x1=\"%.1f\" y1=\"%g\" x2=\"%.1f\" y2=\"%g\" stroke=\"#ddd\"/><text x=\"%.1f\" y=\"%g\" "
        "text-anchor=\"middle\">%g</text>\n",
        X(v), Y0, X(v), Y0 + S, X(v), Y0 + S + 16, std::abs(v) < 1e-9 ? 0.0 : v);
  for (double v = std::ceil(lo.y() / step) * step; v <= lo.y() + span; v += step)
    add("<line x1=\"%g\" y1=\"%.1f\" x2=\"%g\" y2=\"%.1f\" stroke=\"#ddd\"/><text x=\"%g\" y=\"%.1f\" "
        "text-anchor=\"end\">%g</text>\n",
        X0, Y(v), X0 + S, Y(v), X0 - 6, Y(v) + 4, std::abs(v) < 1e-9 ? 0.0 : v);
  add("<text x=\"%g\" y=\"%g\" text-anchor=\"middle\">H_x (uT, level frame, forward)</text>\n", X0 + S / 2, Y0 + S + 36);
  add("<text transform=\"translate(%g %g) rotate(-90)\" text-anchor=\"middle\">H_y (uT, left)</text>\n", X0 - 48, Y0 + S / 2);
  auto polyline = [&](const std::vector<Eigen::Vector2d>& pts, const char* colour, const char* dash) {
    svg += "<polyline fill=\"none\" stroke=\"" + std::string(colour) + "\" stroke-width=\"1.5\"" + dash + " points=\"";
    for (const auto& p : pts) add("%.1f,%.1f ", X(p.x()), Y(p.y()));
    svg += "\"/>\n";
  };
  polyline(ellipse, "#1a9641", "");
  polyline(circle, "#777", " stroke-dasharray=\"5,4\"");
  for (std::size_t i = 0; i < raw.size(); ++i)
    add("<circle cx=\"%.1f\" cy=\"%.1f\" r=\"5\" fill=\"none\" stroke=\"%s\" stroke-width=\"2\"/>"
        "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"1.8\" fill=\"#2b5fd9\"/>\n",
        X(raw[i].x()), Y(raw[i].y()), weight_colour(r.ellipse.weights[i]).c_str(), X(raw[i].x()), Y(raw[i].y()));
  for (const auto& p : corrected) add("<circle cx=\"%.1f\" cy=\"%.1f\" r=\"2.5\" fill=\"#444\"/>\n", X(p.x()), Y(p.y()));
  const Eigen::Vector2d& hc = c.hard_iron_uT;
  add("<path d=\"M%.1f %.1fh20M%.1f %.1fv20\" stroke=\"black\" stroke-width=\"2\"/>\n", X(hc.x()) - 10, Y(hc.y()),
      X(hc.x()), Y(hc.y()) - 10);
  // Legend: the weight scale, then the symbols.
  const double LX = 600;
  add("<text x=\"%g\" y=\"%g\">Huber weight</text>\n", LX, Y0 + 10);
  for (int i = 0; i < 10; ++i)
    add("<rect x=\"%g\" y=\"%g\" width=\"18\" height=\"15\" fill=\"%s\"/>\n", LX, Y0 + 20 + 15 * i,
        weight_colour(1.0 - i / 9.0).c_str());
  add("<text x=\"%g\" y=\"%g\">1.0</text><text x=\"%g\" y=\"%g\">0.0</text>\n", LX + 24, Y0 + 32, LX + 24, Y0 + 167);
  double ly = Y0 + 200;
  add("<circle cx=\"%g\" cy=\"%g\" r=\"5\" fill=\"none\" stroke=\"%s\" stroke-width=\"2\"/><circle cx=\"%g\" cy=\"%g\" "
      "r=\"1.8\" fill=\"#2b5fd9\"/><text x=\"%g\" y=\"%g\">raw</text>\n",
      LX + 9, ly, weight_colour(1).c_str(), LX + 9, ly, LX + 24, ly + 4);
  ly += 22;
  add("<circle cx=\"%g\" cy=\"%g\" r=\"2.5\" fill=\"#444\"/><text x=\"%g\" y=\"%g\">corrected</text>\n", LX + 9, ly, LX + 24, ly + 4);
  ly += 22;
  add("<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"#1a9641\" stroke-width=\"1.5\"/><text x=\"%g\" y=\"%g\">fitted "
      "ellipse</text>\n",
      LX, ly, LX + 18, ly, LX + 24, ly + 4);
  ly += 22;
  add("<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"#777\" stroke-dasharray=\"5,4\" stroke-width=\"1.5\"/>"
      "<text x=\"%g\" y=\"%g\">corrected circle</text>\n",
      LX, ly, LX + 18, ly, LX + 24, ly + 4);
  ly += 22;
  add("<path d=\"M%g %gh12M%g %gv12\" stroke=\"black\" stroke-width=\"2\"/><text x=\"%g\" y=\"%g\">centre (hard iron)</text>\n",
      LX + 3, ly, LX + 9, ly - 6, LX + 24, ly + 4);
  svg += "</svg>\n";
  std::ofstream out(path, std::ios::binary);
  out << svg;
  out.close();
  if (!out) throw std::runtime_error(path + ": cannot write the plot");
}

// ---- output ---------------------------------------------------------------------------

struct Outcome {
  std::vector<Point> points;
  mag::CalibrationResult result;
  mag::GateVerdict verdict;
  std::vector<double> heading_deg;  // calibrated magnetic heading at each point
};

void print_summary(std::FILE* out, const CalibrateOptions& o, const Outcome& x) {
  const mag::MagnetometerCalibration& c = x.result.calibration;
  const mag::FitStatistics& s = c.stats;
  std::fprintf(out, "input        %s\n", o.input.c_str());
  std::fprintf(out, "points       %zu footfalls, t %.2f to %.2f s, %.1f %% outliers\n", s.points, x.points.front().t,
               x.points.back().t, 100.0 * s.outlier_fraction);
  std::fprintf(out, "coverage     largest azimuth gap %.1f deg\n", s.max_azimuth_gap_rad / kDeg);
  std::fprintf(out, "misalignment %.2f deg (after levelling)\n", s.misalignment_rad / kDeg);
  std::fprintf(out, "hard iron    %.2f, %.2f uT\n", c.hard_iron_uT.x(), c.hard_iron_uT.y());
  std::fprintf(out, "soft iron    [[%.4f, %.4f], [%.4f, %.4f]]; axis ratio %.3f\n", c.soft_iron_correction(0, 0),
               c.soft_iron_correction(0, 1), c.soft_iron_correction(1, 0), c.soft_iron_correction(1, 1), s.axis_ratio);
  std::fprintf(out, "radius       %.2f uT\n", c.field_radius_uT);
  std::fprintf(out, "residual     %.3f uT RMS (ellipse), %.3f uT RMS (plane)\n", s.ellipse_rms_uT, s.plane_rms_uT);
  std::fprintf(out, "verdict      %s\n", x.verdict.accepted() ? "accepted" : "rejected");
  for (const auto& f : x.verdict.failures) std::fprintf(out, "  gate %s: %s\n", mag::gate_name(f.gate), f.reason.c_str());
  if (x.verdict.accepted()) std::fprintf(out, "calibration  %s\n", o.output.c_str());
  if (!o.plot.empty()) std::fprintf(out, "plot         %s\n", o.plot.c_str());
}

void print_json(std::FILE* out, const CalibrateOptions& o, const Outcome& x) {
  const mag::MagnetometerCalibration& c = x.result.calibration;
  const mag::FitStatistics& s = c.stats;
  JsonWriter w;
  w.begin_object();
  write_json_provenance(w);
  w.field("command", "calibrate").field("config", o.config);
  w.field("input", o.input)
      .field("points", s.points)
      .field("t_start_s", x.points.front().t)
      .field("t_end_s", x.points.back().t)
      .field("max_azimuth_gap_deg", s.max_azimuth_gap_rad / kDeg)
      .field("outlier_fraction", s.outlier_fraction)
      .field("misalignment_deg", s.misalignment_rad / kDeg);
  w.key("hard_iron_uT").begin_array().value(c.hard_iron_uT.x()).value(c.hard_iron_uT.y()).end_array();
  w.key("soft_iron").begin_array();
  for (int r = 0; r < 2; ++r) w.begin_array().value(c.soft_iron_correction(r, 0)).value(c.soft_iron_correction(r, 1)).end_array();
  w.end_array();
  w.field("axis_ratio", s.axis_ratio)
      .field("field_radius_uT", c.field_radius_uT)
      .field("ellipse_rms_uT", s.ellipse_rms_uT)
      .field("plane_rms_uT", s.plane_rms_uT)
      .field("converged", s.converged)
      .field("accepted", x.verdict.accepted());
  w.key("gate_failures").begin_array();
  for (const auto& f : x.verdict.failures) w.begin_object().field("gate", mag::gate_name(f.gate)).field("reason", f.reason).end_object();
  w.end_array();
  w.key("footfalls").begin_array();
  for (std::size_t i = 0; i < x.points.size(); ++i)
    w.begin_object().field("t", x.points[i].t).field("heading_deg", x.heading_deg[i]).field("weight", x.result.ellipse.weights[i]).end_object();
  w.end_array();
  w.field("calibration", x.verdict.accepted() ? o.output : std::string()).field("plot", o.plot).end_object();
  std::fprintf(out, "%s\n", w.str().c_str());
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto opt = std::make_shared<CalibrateOptions>();
  CLI::App* cmd = app.add_subcommand("calibrate", "Calibrate the magnetometer from a log's footfalls (a full turn) and write the calibration file");
  cmd->add_option("--input", opt->input, "IMU log with magnetometer columns (canonical CSV or a sensor's own CSV, optionally .gz; '-' = stdin)")->required();
  cmd->add_option("--sensor", opt->sensor, "Sensor profile name or path; overrides the config's input.sensor");
  cmd->add_option("--config", opt->config, "Deployment configuration (YAML) for the PDR parameters")->check(CLI::ExistingFile);
  cmd->add_option("--output", opt->output, "Calibration file to write (YAML), only if the gates accept; replaced if it exists")->required();
  cmd->add_option("--plot", opt->plot, "SVG of the fit (raw points by Huber weight, ellipse, centre, corrected circle); overwritten if it exists");
  cmd->add_option("--from", opt->from, "Use footfalls at or after this log time (s)")->check(finite_number());
  cmd->add_option("--to", opt->to, "Use footfalls at or before this log time (s)")->check(finite_number());
  cmd->add_option("--min-points", opt->min_points, "Gate: fewest footfalls (default 12)");
  cmd->add_option("--max-gap-deg", opt->max_gap_deg, "Gate: largest azimuth gap between footfalls (default 45)")
      ->check(finite_number());
  cmd->add_flag("--json", opt->json, "Print the summary as one JSON object");
  cmd->add_flag("--no-progress", opt->no_progress, "Never draw the progress bar");
  cmd->callback([opt]() {
    OutputGuard()
        .input("--input", opt->input)
        .input("--config", opt->config)
        .output("--output", opt->output)
        .output("--plot", opt->plot)
        .check();
    const RunConfig config = opt->config.empty() ? RunConfig{} : load_run_config(opt->config);
    const std::string sensor = opt->sensor.empty() ? config.sensor_profile : opt->sensor;
    const SensorProfile profile = load_sensor_profile(sensor, opt->config);
    Outcome x;
    x.points = collect(*opt, profile, config);
    std::vector<Eigen::Vector3d> m;
    for (const auto& p : x.points) m.push_back(p.body);
    mag::CalibrationGateParameters gates;
    gates.min_points = opt->min_points;
    gates.max_azimuth_gap_deg = opt->max_gap_deg;
    bool fitted = false;
    try {
      x.result = mag::MagnetometerCalibrator().calibrate(m);
      fitted = true;
      x.verdict = mag::check_calibration(x.result.calibration, gates);
    } catch (const std::exception& e) {
      // Points that fit no ellipse at all (a straight walk): a rejection like the gates'.
      x.result.calibration.stats.points = m.size();
      x.verdict.failures.push_back({mag::Gate::kConvergence, e.what()});
    }
    // The points are level already: heading from the corrected field with zero tilt.
    for (const auto& p : x.points) x.heading_deg.push_back(mag::heading_rad(x.result.calibration.apply(p.body), p.tilt) / kDeg);
    if (!opt->plot.empty() && fitted) {
      std::vector<Eigen::Vector2d> raw;
      for (const auto& p : m) raw.push_back((x.result.plane.rotation * p).head<2>());
      write_plot(opt->plot, raw, x.result);
    }
    if (x.verdict.accepted()) {
      mag::StoredCalibration stored{x.result.calibration, {}};
      stored.origin = {x.points.front().t, x.points.back().t, opt->input, std::nullopt, false};
      mag::save_calibration(opt->output, stored);
    }
    (opt->json ? print_json : print_summary)(stdout, *opt, x);
    if (!x.verdict.accepted()) {
      const auto& f = x.verdict.failures.front();
      throw std::runtime_error("calibration rejected, not written: " + std::string(mag::gate_name(f.gate)) + ": " + f.reason);
    }
  });
}

}  // namespace pdrnav::cli
