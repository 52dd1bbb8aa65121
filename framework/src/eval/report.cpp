#include "pdrnav/eval/report.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

#include "pdrnav/common/json_writer.hpp"

namespace pdrnav::eval {

namespace {

// std::to_chars rather than printf: the table must not depend on LC_NUMERIC either.
std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  const auto [end, ec] =
      std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  return ec == std::errc{} ? std::string(buf, end) : std::string("-");
}

std::string pad_left(std::string s, std::size_t width) {
  return s.size() < width ? std::string(width - s.size(), ' ') + s : s;
}

std::string pad_right(std::string s, std::size_t width) {
  return s.size() < width ? s + std::string(width - s.size(), ' ') : s;
}

constexpr std::size_t kMetricWidth = 14;
constexpr std::size_t kMetresWidth = 10;
constexpr std::size_t kPctWidth = 15;

std::string row(const std::string& metric, const std::string& metres, const std::string& pct) {
  return pad_right(metric, kMetricWidth) + " " + pad_left(metres, kMetresWidth) + " " +
         pad_left(pct, kPctWidth) + "\n";
}

std::string row(const std::string& metric, double metres, double percent) {
  return row(metric, fixed(metres, 3), fixed(percent, 2));
}

std::string header() { return row("metric", "metres", "% of distance"); }

}  // namespace

std::string format_table(const GcpScore& s) {
  std::string out = "GCP: " + std::to_string(s.strides) + " strides, " +
                    std::to_string(s.missed) + " missed, " + std::to_string(s.footfalls) +
                    " footfalls in the track\n";
  out += "alignment: rotation " + fixed(s.rotation_deg, 1) +
         " deg (counter-clockwise, GCP -> track), " + (s.mirrored ? "mirrored" : "not mirrored") +
         ", anchor stride " + std::to_string(s.anchor_stride) + "\n";
  if (!s.missed_strides.empty()) {
    out += "missed strides (scored against the interpolated track):";
    for (const auto n : s.missed_strides) {
      out += ' ';  // not " " + to_string(): GCC 12 warns falsely (-Wrestrict) on that
      out += std::to_string(n);
    }
    out += '\n';
  }
  out += header();
  out += row("distance", s.distance_m, 100.0);
  out += row("mean error", s.mean_m, s.mean_pct);
  out += row("max error", s.max_m, s.max_pct);
  out += row("final error", s.final_m, s.final_pct);
  return out;
}

std::string format_table(const LoopScore& s) {
  std::string out = "loop closure: " + std::to_string(s.footfalls) + " footfalls\n";
  out += header();
  const double all = s.distance_m > 0.0 ? 100.0 : std::numeric_limits<double>::quiet_NaN();
  out += row("distance", s.distance_m, all);
  out += row("end to start", s.end_to_start_m, s.end_to_start_pct);
  return out;
}

std::string to_json(const GcpScore& s) {
  JsonWriter w;
  w.begin_object()
      .field("mode", "gcp")
      .field("strides", s.strides)
      .field("missed", s.missed);
  w.key("missed_strides").begin_array();
  for (const auto n : s.missed_strides) w.value(n);
  w.end_array()
      .field("footfalls", s.footfalls)
      .field("distance_m", s.distance_m)
      .field("mean_m", s.mean_m)
      .field("max_m", s.max_m)
      .field("final_m", s.final_m)
      .field("mean_pct", s.mean_pct)
      .field("max_pct", s.max_pct)
      .field("final_pct", s.final_pct)
      .field("mirrored", s.mirrored)
      .field("rotation_deg", s.rotation_deg)
      .field("anchor_stride", s.anchor_stride)
      .end_object();
  return w.str();
}

std::string to_json(const LoopScore& s) {
  JsonWriter w;
  w.begin_object()
      .field("mode", "loop")
      .field("footfalls", s.footfalls)
      .field("distance_m", s.distance_m)
      .field("end_to_start_m", s.end_to_start_m)
      .field("end_to_start_pct", s.end_to_start_pct)
      .end_object();
  return w.str();
}

}  // namespace pdrnav::eval
