#include "pdrnav/eval/report.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <system_error>
#include <vector>

#include "pdrnav/common/json_provenance.hpp"
#include "pdrnav/common/printable.hpp"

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

// The stride figures, two lines.
std::string stride_lines(const StrideMetrics& m) {
  return "strides: length ratio (median, track / truth) " + fixed(m.stride_ratio_median, 4) + ", similarity scale " +
         fixed(m.similarity_scale, 4) + " over " + std::to_string(m.ratio_strides) + " strides\n" +
         "stride heading error: mean " + fixed(m.heading_mean_deg, 2) + " deg, RMS " + fixed(m.heading_rms_deg, 2) +
         " deg, max " + fixed(m.heading_max_deg, 2) + " deg\n";
}

void stride_fields(JsonWriter& w, const StrideMetrics& m) {
  w.field("stride_ratio", m.stride_ratio_median)
      .field("similarity_scale", m.similarity_scale)
      .field("scored_strides", m.ratio_strides)
      .field("stride_heading_mean_deg", m.heading_mean_deg)
      .field("stride_heading_rms_deg", m.heading_rms_deg)
      .field("stride_heading_max_deg", m.heading_max_deg);
}

// Per-context table: the name left-aligned, then right-aligned numeric columns.
constexpr std::size_t kContextWidth = 12;
constexpr std::size_t kCellWidth = 10;

std::string context_row(const std::string& name, const std::vector<std::string>& cells) {
  std::string out = pad_right(name, kContextWidth);
  for (const auto& c : cells) {
    out += ' ';
    out += pad_left(c, kCellWidth);
  }
  out += '\n';
  return out;
}

std::string percent(double fraction) { return std::isfinite(fraction) ? fixed(100.0 * fraction, 1) : "-"; }

// Agreement per true context and the confusion table (rows truth, columns track).
std::string context_agreement_lines(const std::optional<ContextAgreement>& a) {
  if (!a) return "context agreement: none (the track has no context)\n";
  std::string out = "context agreement: " + std::to_string(a->agree) + " of " + std::to_string(a->scored) +
                    " scored footfalls agree (" + percent(a->overall) + " %), " + std::to_string(a->footfalls - a->scored) +
                    " not scored (" + fixed(a->grace_s, 1) + " s after the first footfall and each of " +
                    std::to_string(a->changes) + " true changes)";
  out += a->classified == 0 ? "; nothing classified (every track context unknown)\n" : "\n";
  // The names come from the files: no control bytes on the terminal.
  out += context_row("truth", {"footfalls", "scored", "agree", "agree_%"});
  for (const auto& r : a->contexts) {
    out += context_row(printable(r.name), {std::to_string(r.footfalls), std::to_string(r.scored),
                                           std::to_string(r.agree), percent(r.agreement)});
  }
  std::vector<std::string> columns;
  for (const auto& c : a->track_contexts) columns.push_back(printable(c));
  out += context_row("truth\\track", columns);
  for (std::size_t i = 0; i < a->contexts.size(); ++i) {
    std::vector<std::string> cells;
    for (const auto n : a->confusion[i]) cells.push_back(std::to_string(n));
    out += context_row(printable(a->contexts[i].name), cells);
  }
  return out;
}

void context_agreement_field(JsonWriter& w, const std::optional<ContextAgreement>& a) {
  w.key("context_agreement");
  if (!a) {
    w.null();
    return;
  }
  w.begin_object()
      .field("overall", a->overall)
      .field("grace_s", a->grace_s)
      .field("changes", a->changes)
      .field("footfalls", a->footfalls)
      .field("scored", a->scored)
      .field("agree", a->agree)
      .field("classified", a->classified);
  w.key("contexts").begin_object();
  for (const auto& r : a->contexts) {
    w.key(r.name)
        .begin_object()
        .field("footfalls", r.footfalls)
        .field("scored", r.scored)
        .field("agree", r.agree)
        .field("agreement", r.agreement)
        .end_object();
  }
  w.end_object();
  w.key("confusion").begin_object();
  for (std::size_t i = 0; i < a->contexts.size(); ++i) {
    w.key(a->contexts[i].name).begin_object();
    for (std::size_t j = 0; j < a->track_contexts.size(); ++j) w.field(a->track_contexts[j], a->confusion[i][j]);
    w.end_object();
  }
  w.end_object().end_object();
}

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
  out += stride_lines(s.stride_stats);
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

std::string format_table(const std::vector<DisturbanceScore>& scores, const DisturbanceClasses& c) {
  std::string out = "disturbance flags (inside: anomaly >= " + fixed(c.inside_heading_deg, 1) + " deg or " +
                    fixed(c.inside_field_uT, 1) + " uT; outside: < " + fixed(c.outside_heading_deg, 1) + " deg and < " +
                    fixed(c.outside_field_uT, 1) + " uT)\n";
  out += context_row("instance", {"class", "footfalls", "flagged", "flagged_%"});
  for (const auto& d : scores) {
    const std::pair<const char*, const FlagCount*> classes[] = {
        {"inside", &d.inside}, {"outside", &d.outside}, {"grey", &d.grey}, {"calibrating", &d.calibrating}};
    for (const auto& [name, k] : classes)
      out += context_row(d.instance, {name, std::to_string(k->footfalls), std::to_string(k->flagged), fixed(k->flagged_pct(), 1)});
  }
  return out;
}

std::string format_table(const TruthScore& s, std::optional<std::uint64_t> seed) {
  std::string out = "truth: " + std::to_string(s.footfalls) + " footfalls in the track, " +
                    std::to_string(s.truth_footfalls) + " truth stances";
  if (seed) out += " (seed " + std::to_string(*seed) + ")";
  out += "\nfootfalls: " + std::to_string(s.matched) + " matched (mean |dt| " +
         fixed(s.match_mean_abs_dt_s, 3) + " s), " + std::to_string(s.missed) + " missed, " +
         std::to_string(s.extra) + " extra\n";
  if (s.aligned) {
    out += "alignment: rotation " + fixed(s.rotation_deg, 2) +
           " deg (counter-clockwise, applied to the track), anchor footfall " +
           std::to_string(s.anchor_footfall) + "\n";
  } else {
    out += "alignment: none (scored in the world frame)\n";
  }
  out += header();
  const double all = s.distance_m > 0.0 ? 100.0 : std::numeric_limits<double>::quiet_NaN();
  out += row("distance", s.distance_m, all);
  out += row("mean error", s.mean_m, s.mean_pct);
  out += row("max error", s.max_m, s.max_pct);
  out += row("final error", s.final_m, s.final_pct);
  out += row("vertical mean", fixed(s.vertical_mean_m, 3), "-");
  out += row("vertical max", fixed(s.vertical_max_m, 3), "-");
  out += row("vertical final", fixed(s.vertical_final_m, 3), "-");
  out += "heading error: mean " + fixed(s.heading_mean_deg, 2) + " deg, mean |e| " +
         fixed(s.heading_mean_abs_deg, 2) + " deg, RMS " + fixed(s.heading_rms_deg, 2) +
         " deg, max " + fixed(s.heading_max_deg, 2) + " deg\n";
  out += stride_lines(s.stride_stats);
  out += context_row("context", {"footfalls", "distance_m", "mean_m", "max_m", "drift_%",
                                 "|hdg|_deg"});
  for (const auto& c : s.contexts) {
    out += context_row(c.name, {std::to_string(c.footfalls), fixed(c.distance_m, 3),
                                fixed(c.mean_m, 3), fixed(c.max_m, 3), fixed(c.drift_pct, 2),
                                fixed(c.heading_mean_abs_deg, 2)});
  }
  out += context_agreement_lines(s.context_agreement);
  return out;
}

std::string to_json(const GcpScore& s) {
  JsonWriter w;
  w.begin_object();
  write_json_provenance(w);
  w.field("command", "evaluate")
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
      .field("anchor_stride", s.anchor_stride);
  stride_fields(w, s.stride_stats);
  w.end_object();
  return w.str();
}

std::string to_json(const LoopScore& s) {
  JsonWriter w;
  w.begin_object();
  write_json_provenance(w);
  w.field("command", "evaluate")
      .field("mode", "loop")
      .field("footfalls", s.footfalls)
      .field("distance_m", s.distance_m)
      .field("end_to_start_m", s.end_to_start_m)
      .field("end_to_start_pct", s.end_to_start_pct)
      .end_object();
  return w.str();
}

std::string to_json(const TruthScore& s, std::optional<std::uint64_t> seed,
                    const std::vector<DisturbanceScore>* disturbance) {
  JsonWriter w;
  w.begin_object();
  write_json_provenance(w);
  w.field("command", "evaluate")
      .field("mode", "truth")
      .field("footfalls", s.footfalls)
      .field("truth_footfalls", s.truth_footfalls)
      .field("matched", s.matched)
      .field("missed", s.missed)
      .field("extra", s.extra)
      .field("match_mean_abs_dt_s", s.match_mean_abs_dt_s)
      .field("distance_m", s.distance_m)
      .field("mean_m", s.mean_m)
      .field("max_m", s.max_m)
      .field("final_m", s.final_m)
      .field("mean_pct", s.mean_pct)
      .field("max_pct", s.max_pct)
      .field("final_pct", s.final_pct)
      .field("vertical_mean_m", s.vertical_mean_m)
      .field("vertical_max_m", s.vertical_max_m)
      .field("vertical_final_m", s.vertical_final_m)
      .field("heading_mean_deg", s.heading_mean_deg)
      .field("heading_mean_abs_deg", s.heading_mean_abs_deg)
      .field("heading_rms_deg", s.heading_rms_deg)
      .field("heading_max_deg", s.heading_max_deg);
  stride_fields(w, s.stride_stats);
  w.field("aligned", s.aligned)
      .field("rotation_deg", s.rotation_deg);
  w.key("anchor_footfall");
  if (s.aligned) {
    w.value(s.anchor_footfall);
  } else {
    w.null();
  }
  w.key("contexts").begin_object();
  for (const auto& c : s.contexts) {
    w.key(c.name)
        .begin_object()
        .field("footfalls", c.footfalls)
        .field("distance_m", c.distance_m)
        .field("mean_m", c.mean_m)
        .field("max_m", c.max_m)
        .field("drift_m", c.drift_m)
        .field("drift_pct", c.drift_pct)
        .field("vertical_mean_m", c.vertical_mean_m)
        .field("heading_mean_abs_deg", c.heading_mean_abs_deg)
        .field("heading_max_deg", c.heading_max_deg)
        .end_object();
  }
  w.end_object();
  context_agreement_field(w, s.context_agreement);
  if (seed) w.field("seed", *seed);
  if (disturbance) {
    w.key("disturbance").begin_array();
    for (const auto& d : *disturbance) {
      w.begin_object().field("instance", d.instance);
      const std::pair<const char*, const FlagCount*> classes[] = {
          {"inside", &d.inside}, {"outside", &d.outside}, {"grey", &d.grey}, {"calibrating", &d.calibrating}};
      for (const auto& [name, c] : classes)
        w.key(name).begin_object().field("footfalls", c->footfalls).field("flagged", c->flagged).field("flagged_pct", c->flagged_pct()).end_object();
      w.field("unmatched", d.unmatched).end_object();
    }
    w.end_array();
  }
  w.end_object();
  return w.str();
}

}  // namespace pdrnav::eval
