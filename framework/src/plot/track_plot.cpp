#include "pdrnav/plot/track_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "pdrnav/common/json_provenance.hpp"
#include "pdrnav/common/json_writer.hpp"
#include "pdrnav/plot/plot_axes.hpp"
#include "pdrnav/plot/svg_document.hpp"

namespace pdrnav::plot {

namespace {

using A = SvgDocument::Attributes;
std::string num(double v) { return SvgDocument::number(v); }

// Layout, px.
constexpr double kWidth = 1000;
constexpr double kLeft = 84;               // room for tick labels and the y title
constexpr double kPlotWidth = kWidth - kLeft - 26;
constexpr double kPlanMinHeight = 380;
constexpr double kPlanMaxHeight = 820;
constexpr double kBelowAxes = 48;          // tick labels and the x title under a frame
constexpr double kLegendRow = 20;
constexpr double kPanelTitle = 30;
constexpr double kPanelHeight = 210;

// Colours: tracks never share a hue with a context band under them.
const char* const kTrackColours[] = {"#1f5fbf", "#d62728", "#111111", "#17becf", "#8c564b", "#e377c2", "#7f7f00"};
const char* track_colour(std::size_t i) { return kTrackColours[i % std::size(kTrackColours)]; }
constexpr const char* kTruthColour = "#8a8a8a";

std::string context_colour(const std::string& name, const std::vector<std::string>& known) {
  if (name == "outdoor") return "#2ca02c";
  if (name == "indoor") return "#ff7f0e";
  if (name == "tunnel") return "#9467bd";
  if (name == "unknown") return "#9e9e9e";
  // Contexts a configuration names itself: by order of appearance.
  static const char* const extra[] = {"#bcbd22", "#e7298a", "#66a61e", "#a6761d", "#1b9e77"};
  const auto at = std::find(known.begin(), known.end(), name);
  return extra[static_cast<std::size_t>(at - known.begin()) % std::size(extra)];
}

// Approximate advance of a sans-serif line (DejaVu Sans averages ~0.6 em; UTF-8 continuation
// bytes do not count).
double text_width(const std::string& s, double font) {
  std::size_t chars = 0;
  for (unsigned char c : s) chars += (c & 0xC0) != 0x80;
  return 0.6 * font * static_cast<double>(chars);
}
// The largest font up to `font` at which s fits in `width`.
double fitting_font(const std::string& s, double width, double font) {
  const double w = text_width(s, font);
  return w > width ? std::max(8.0, font * width / w) : font;
}

std::string fmt(const char* f, double v) {
  if (!std::isfinite(v)) return "n/a";  // a percentage of no distance
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}
std::string metres(double m) { return fmt(std::fabs(m) >= 100 ? "%.0f m" : "%.1f m", m); }

// Runs of equal context along a sequence: [first, last] indices, both inclusive.
struct Run {
  std::string context;
  std::size_t first = 0, last = 0;
};
template <typename Get>
std::vector<Run> runs_of(std::size_t n, Get context_at) {
  std::vector<Run> runs;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string& c = context_at(i);
    if (!runs.empty() && runs.back().context == c) {
      runs.back().last = i;
    } else {
      runs.push_back({c, i, i});
    }
  }
  return runs;
}

void note_context(std::vector<std::string>& list, const std::string& c) {
  if (std::find(list.begin(), list.end(), c) == list.end()) list.push_back(c);
}

// Points of a polyline closer than `min_px` to the last kept one dropped (the last kept).
std::vector<SvgPoint> thinned(const std::vector<SvgPoint>& pts, double min_px) {
  std::vector<SvgPoint> r;
  for (const auto& p : pts)
    if (r.empty() || std::hypot(p.x - r.back().x, p.y - r.back().y) >= min_px) r.push_back(p);
  if (!pts.empty() && r.size() > 1 && (r.back().x != pts.back().x || r.back().y != pts.back().y)) r.push_back(pts.back());
  return r;
}

struct LegendItem {
  enum class Mark { line, band, gcp, start, end } mark;
  std::string colour;
  std::string label;
  bool own_row = false;  // a track with its figures: a line of its own
  double x = 0, y = 0;   // placed by layout_legend
};

// Places the items from `top`; returns the height used.
double layout_legend(std::vector<LegendItem>& items, double top) {
  double x = kLeft, y = top;
  for (auto& it : items) {
    const double w = 30 + text_width(it.label, 12) + 26;
    if (it.own_row || x + w > kLeft + kPlotWidth) {
      if (x > kLeft) y += kLegendRow;
      x = kLeft;
    }
    it.x = x;
    it.y = y;
    if (it.own_row) {
      y += kLegendRow;
    } else {
      x += w;
    }
  }
  if (x > kLeft) y += kLegendRow;
  return y - top;
}

class Figure {
 public:
  Figure(const PlotInput& in, const std::string& title, TrackPlotSummary& summary) : in_(in), s_(summary) {
    collect_contexts();
    const std::string name = title.empty() ? in.tracks.front().label : title;
    s_.title = in.tracks.size() == 1 ? name + ": " + track_figures(in.tracks.front()) : name;
    plan_axes();
    double y = plan_->box().top + plan_->box().height + kBelowAxes + 8;
    legend_items();
    y += layout_legend(legend_, y) + 6;
    s_.panels.push_back("plan");
    if (in.kind == TruthKind::gcp) {
      panel_tops_.push_back(y);
      s_.panels.push_back("gcp_error_vs_distance");
      y += kPanelTitle + kPanelHeight + kBelowAxes;
    } else if (in.kind == TruthKind::simulation) {
      for (const char* p : {"error_vs_distance", "heading_error_vs_time"}) {
        panel_tops_.push_back(y);
        s_.panels.push_back(p);
        y += kPanelTitle + kPanelHeight + kBelowAxes;
      }
    }
    s_.width = kWidth;
    s_.height = std::ceil(y + 8);
  }

  std::string draw() {
    SvgDocument svg(s_.width, s_.height);
    svg.element("rect", {{"width", "100%"}, {"height", "100%"}, {"fill", "white"}});
    draw_title(svg);
    draw_plan(svg);
    draw_legend(svg);
    if (in_.kind == TruthKind::gcp) draw_gcp_errors(svg, panel_tops_[0]);
    if (in_.kind == TruthKind::simulation) {
      draw_truth_panel(svg, panel_tops_[0], false);
      draw_truth_panel(svg, panel_tops_[1], true);
    }
    return svg.finish();
  }

 private:
  void collect_contexts() {
    for (const auto& t : in_.tracks)
      for (const auto& r : t.rows)
        if (!r.context.empty()) note_context(s_.contexts, r.context);
    // The truth's contexts shade the error panels when there are several.
    if (in_.kind == TruthKind::simulation) {
      std::vector<std::string> truth;
      for (const auto& f : in_.tracks.front().truth->per_footfall) note_context(truth, f.context);
      if (truth.size() > 1) {
        shade_truth_ = true;
        for (const auto& c : truth) note_context(s_.contexts, c);
      }
    }
  }

  void plan_axes() {
    Range x, y;
    const auto include = [&](double px, double py) {
      x.include(px);
      y.include(py);
    };
    for (const auto& t : in_.tracks)
      for (const auto& p : t.plan) include(p.x, p.y);
    for (const auto& g : in_.gcps) include(g.at.x, g.at.y);
    for (const auto& p : in_.truth_path) include(p.x, p.y);
    include(0.0, 0.0);  // the start point
    plan_ = PlotAxes::equal_aspect(kLeft, 74, kPlotWidth, x, y, kPlanMinHeight, kPlanMaxHeight);
  }

  void legend_items() {
    for (std::size_t i = 0; i < in_.tracks.size(); ++i)
      legend_.push_back({LegendItem::Mark::line, track_colour(i),
                         in_.tracks[i].label + "  " + track_figures(in_.tracks[i]), true});
    if (in_.kind == TruthKind::simulation) legend_.push_back({LegendItem::Mark::line, kTruthColour, "truth (simulator)"});
    if (in_.kind == TruthKind::gcp) legend_.push_back({LegendItem::Mark::gcp, "#333", "ground-control point (stride number)"});
    legend_.push_back({LegendItem::Mark::start, "#333", "start"});
    legend_.push_back({LegendItem::Mark::end, "#333", "end"});
    for (const auto& c : s_.contexts) legend_.push_back({LegendItem::Mark::band, context_colour(c, s_.contexts), "context: " + c});
    for (const auto& it : legend_) s_.legend.push_back(it.label);
  }

  void draw_title(SvgDocument& svg) {
    svg.text(s_.title, {{"class", "title"},
                        {"x", num(kLeft)},
                        {"y", "30"},
                        {"font-size", num(fitting_font(s_.title, kWidth - kLeft - 10, 19))},
                        {"font-weight", "bold"},
                        {"fill", "#111"}});
    const std::string sub = subtitle();
    svg.text(sub, {{"class", "subtitle"},
                   {"x", num(kLeft)},
                   {"y", "52"},
                   {"font-size", num(fitting_font(sub, kWidth - kLeft - 10, 13))},
                   {"fill", "#555"}});
  }

  std::string subtitle() const {
    const PlotTrack& t = in_.tracks.front();
    const std::string which = in_.tracks.size() > 1 ? "the first track" : "the track";
    if (in_.kind == TruthKind::gcp)
      return std::to_string(in_.gcps.size()) + " ground-control points (" + file_name(in_.truth_source) + "), turned " +
             fmt("%.1f", t.gcp->rotation_deg) + "\u00B0" + (t.gcp->mirrored ? " and mirrored" : "") + " onto " + which +
             " about its start";
    if (in_.kind == TruthKind::simulation) {
      std::string s = "simulator truth (" + file_name(in_.truth_source) +
                      (in_.seed ? ", seed " + std::to_string(*in_.seed) : std::string()) + "), ";
      return s + (t.truth->aligned ? which + " turned " + fmt("%.1f", t.truth->rotation_deg) + "\u00B0 about its start"
                                   : "tracks in the world frame as they are");
    }
    return "no ground truth (--gcp FILE or --truth DIR)";
  }

  static std::string file_name(const std::string& path) {
    std::string p = path;
    while (p.size() > 1 && p.back() == '/') p.pop_back();
    const auto at = p.find_last_of('/');
    return at == std::string::npos ? p : p.substr(at + 1);
  }

  void draw_plan(SvgDocument& svg) {
    const PlotAxes& a = *plan_;
    svg.open("g", {{"class", "panel"}, {"id", "plan"}});
    a.draw(svg, "east (m)", "north (m)");
    // Context bands under everything else.
    for (std::size_t i = 0; i < in_.tracks.size(); ++i) {
      const auto& t = in_.tracks[i];
      if (t.rows.size() < 2) continue;
      // Step k (row k-1 -> k) in the context of the footfall that ends it.
      const auto runs = runs_of(t.rows.size() - 1, [&](std::size_t k) -> const std::string& { return t.rows[k + 1].context; });
      for (const auto& r : runs) {
        if (r.context.empty()) continue;
        std::vector<SvgPoint> pts;
        for (std::size_t k = r.first; k <= r.last + 1; ++k) pts.push_back(a.at(t.plan[k].x, t.plan[k].y));
        svg.element("polyline", {{"class", "context-band"},
                                 {"data-context", r.context},
                                 {"data-track", std::to_string(i)},
                                 {"points", SvgDocument::points(pts)},
                                 {"fill", "none"},
                                 {"stroke", context_colour(r.context, s_.contexts)},
                                 {"stroke-opacity", "0.35"},
                                 {"stroke-width", "12"},
                                 {"stroke-linecap", "round"},
                                 {"stroke-linejoin", "round"}});
        ++s_.tracks[i].context_bands;
      }
    }
    if (!in_.truth_path.empty()) {
      std::vector<SvgPoint> pts;
      for (const auto& p : in_.truth_path) pts.push_back(a.at(p.x, p.y));
      pts = thinned(pts, 0.75);
      s_.truth_points = pts.size();
      svg.element("polyline", {{"class", "truth"},
                               {"points", SvgDocument::points(pts)},
                               {"fill", "none"},
                               {"stroke", kTruthColour},
                               {"stroke-width", "2.5"},
                               {"stroke-linejoin", "round"}});
    }
    if (!in_.gcps.empty()) draw_gcps(svg, a);
    for (std::size_t i = 0; i < in_.tracks.size(); ++i) {
      std::vector<SvgPoint> pts;
      for (const auto& p : in_.tracks[i].plan) pts.push_back(a.at(p.x, p.y));
      s_.tracks[i].points = pts.size();
      svg.element("polyline", {{"class", "track"},
                               {"id", "track-" + std::to_string(i)},
                               {"data-file", in_.tracks[i].label},
                               {"points", SvgDocument::points(pts)},
                               {"fill", "none"},
                               {"stroke", track_colour(i)},
                               {"stroke-width", "2"},
                               {"stroke-linejoin", "round"}});
    }
    for (std::size_t i = 0; i < in_.tracks.size(); ++i) {
      const auto& plan = in_.tracks[i].plan;
      start_mark(svg, a.at(plan.front().x, plan.front().y), track_colour(i));
      end_mark(svg, a.at(plan.back().x, plan.back().y), track_colour(i));
    }
    draw_scale_bar(svg, a);
    svg.close();
  }

  // cls: "start", "end", "gcp" in the plan view; the legend's samples are "legend-mark".
  static void start_mark(SvgDocument& svg, SvgPoint p, const std::string& colour, const char* cls = "start") {
    svg.element("circle", {{"class", cls}, {"cx", num(p.x)}, {"cy", num(p.y)}, {"r", "6"},
                           {"fill", "white"}, {"stroke", colour}, {"stroke-width", "2.2"}});
  }
  static void end_mark(SvgDocument& svg, SvgPoint p, const std::string& colour, const char* cls = "end") {
    svg.element("rect", {{"class", cls}, {"x", num(p.x - 5)}, {"y", num(p.y - 5)}, {"width", "10"},
                         {"height", "10"}, {"fill", colour}, {"stroke", "white"}, {"stroke-width", "1"}});
  }
  static void gcp_mark(SvgDocument& svg, SvgPoint p, const char* cls = "gcp") {
    svg.element("circle", {{"class", cls}, {"cx", num(p.x)}, {"cy", num(p.y)}, {"r", "3.5"},
                           {"fill", "white"}, {"stroke", "#333"}, {"stroke-width", "1.3"}});
  }

  void draw_gcps(SvgDocument& svg, const PlotAxes& a) {
    std::vector<SvgPoint> pts;
    for (const auto& g : in_.gcps) pts.push_back(a.at(g.at.x, g.at.y));
    // The walked path between the markers, so their order reads at a glance.
    svg.element("polyline", {{"class", "gcp-path"}, {"points", SvgDocument::points(pts)}, {"fill", "none"},
                             {"stroke", "#999"}, {"stroke-width", "1"}, {"stroke-dasharray", "4 3"}});
    svg.open("g", {{"class", "gcps"}});
    for (const auto& p : pts) gcp_mark(svg, p);
    svg.close();
    s_.gcp_markers = pts.size();
    // About fifteen labels at most: every 1, 2, 5, 10, ... strides, and the last one.
    const auto n = static_cast<long long>(in_.gcps.size());
    long long every = 1;
    for (long long mag = 1; n / every > 15; mag *= 10)
      for (const long long m : {1, 2, 5})
        if (n / every > 15) every = m * mag;
    svg.open("g", {{"class", "gcp-labels"}, {"font-size", "10"}, {"fill", "#444"}});
    for (std::size_t i = 0; i < in_.gcps.size(); ++i) {
      if (in_.gcps[i].stride % every != 0 && i + 1 != in_.gcps.size()) continue;
      svg.text(std::to_string(in_.gcps[i].stride), {{"x", num(pts[i].x + 5)}, {"y", num(pts[i].y - 5)}});
    }
    svg.close();
  }

  static void draw_scale_bar(SvgDocument& svg, const PlotAxes& a) {
    const double len_m = PlotAxes::nice_step(a.x_range().span(), 5);
    const double len_px = len_m * a.x_scale();
    const double x0 = a.box().left + 14;
    const double y0 = a.box().top + a.box().height - 14;
    const std::string label = PlotAxes::tick_label(len_m, len_m) + " m";
    svg.open("g", {{"class", "scale-bar"}});
    svg.element("rect", {{"x", num(x0 - 8)}, {"y", num(y0 - 28)}, {"width", num(len_px + 16)}, {"height", "36"},
                         {"fill", "white"}, {"fill-opacity", "0.85"}, {"stroke", "#bbb"}});
    // A bar with end ticks. (Built by appending: "M" + std::string warns falsely in GCC 12,
    // -Wrestrict, PR 105329.)
    std::string d(1, 'M');
    for (const std::string& part : {num(x0), std::string(" "), num(y0 - 6), std::string("V"), num(y0),
                                    std::string("H"), num(x0 + len_px), std::string("V"), num(y0 - 6)})
      d += part;
    svg.element("path", {{"d", d}, {"fill", "none"}, {"stroke", "#111"}, {"stroke-width", "2.5"}});
    svg.text(label, {{"x", num(x0 + 0.5 * len_px)}, {"y", num(y0 - 11)}, {"text-anchor", "middle"},
                     {"font-size", "12"}, {"fill", "#111"}});
    svg.close();
  }

  void draw_legend(SvgDocument& svg) {
    svg.open("g", {{"class", "legend"}, {"font-size", "12"}, {"fill", "#222"}});
    for (const auto& it : legend_) {
      svg.open("g", {{"class", "legend-entry"}});
      const double cy = it.y + 6;
      const double x = it.x;
      switch (it.mark) {
        case LegendItem::Mark::line:
          svg.element("line", {{"x1", num(x)}, {"y1", num(cy)}, {"x2", num(x + 24)}, {"y2", num(cy)},
                               {"stroke", it.colour}, {"stroke-width", it.colour == kTruthColour ? "2.5" : "2"}});
          break;
        case LegendItem::Mark::band:
          svg.element("line", {{"x1", num(x + 2)}, {"y1", num(cy)}, {"x2", num(x + 22)}, {"y2", num(cy)},
                               {"stroke", it.colour}, {"stroke-opacity", "0.35"}, {"stroke-width", "12"},
                               {"stroke-linecap", "round"}});
          break;
        case LegendItem::Mark::gcp: gcp_mark(svg, {x + 12, cy}, "legend-mark"); break;
        case LegendItem::Mark::start: start_mark(svg, {x + 12, cy}, it.colour, "legend-mark"); break;
        case LegendItem::Mark::end: end_mark(svg, {x + 12, cy}, it.colour, "legend-mark"); break;
      }
      svg.text(it.label, {{"x", num(x + 30)}, {"y", num(cy + 4)}});
      svg.close();
    }
    svg.close();
  }

  void panel_title(SvgDocument& svg, double top, const std::string& text) {
    svg.text(text, {{"class", "panel-title"}, {"x", num(kLeft)}, {"y", num(top + 18)}, {"font-size", "14"},
                    {"font-weight", "bold"}, {"fill", "#222"}});
  }

  void draw_gcp_errors(SvgDocument& svg, double top) {
    Range x, y;
    y.include(0.0);
    x.include(0.0);
    for (const auto& t : in_.tracks)
      for (const auto& s : t.gcp->per_stride) y.include(s.error_m);
    for (const auto& g : in_.gcps) x.include(g.distance_m);
    y.include(y.hi * 1.05);
    const PlotAxes a({kLeft, top + kPanelTitle, kPlotWidth, kPanelHeight}, x, y);
    svg.open("g", {{"class", "panel"}, {"id", "gcp_error_vs_distance"}});
    bool missed = false;
    for (const auto& t : in_.tracks) missed = missed || t.gcp->missed > 0;
    panel_title(svg, top, std::string("Position error at each ground-control point") +
                              (missed ? " (hollow: a stride without a footfall)" : ""));
    a.draw(svg, "distance walked (m)", "error at GCP (m)");
    for (std::size_t i = 0; i < in_.tracks.size(); ++i) {
      const auto& per = in_.tracks[i].gcp->per_stride;
      std::vector<SvgPoint> pts;
      for (std::size_t k = 0; k < per.size(); ++k) pts.push_back(a.at(in_.gcps[k].distance_m, per[k].error_m));
      svg.element("polyline", {{"class", "error-series"}, {"data-track", std::to_string(i)},
                               {"points", SvgDocument::points(pts)}, {"fill", "none"}, {"stroke", track_colour(i)},
                               {"stroke-width", "1.5"}});
      svg.open("g", {{"class", "error-markers"}, {"stroke", track_colour(i)}, {"stroke-width", "1.2"}});
      for (std::size_t k = 0; k < per.size(); ++k)
        svg.element("circle", {{"cx", num(pts[k].x)}, {"cy", num(pts[k].y)}, {"r", "2.6"},
                               {"fill", per[k].missed ? "white" : track_colour(i)}});
      svg.close();
    }
    svg.close();
  }

  // Error vs distance (heading = false) or heading error vs time.
  void draw_truth_panel(SvgDocument& svg, double top, bool heading) {
    auto xv = [&](const eval::TruthFootfallResult& f) { return heading ? f.t : f.path_m; };
    auto yv = [&](const eval::TruthFootfallResult& f) { return heading ? f.heading_error_deg : f.horizontal_m; };
    Range x, y;
    if (!heading) {
      x.include(0.0);
      y.include(0.0);
    }
    for (const auto& t : in_.tracks)
      for (const auto& f : t.truth->per_footfall) {
        x.include(xv(f));
        y.include(yv(f));
      }
    if (heading) {
      const double m = std::max({std::fabs(y.lo), std::fabs(y.hi), 1.0});
      y = {-m, m, true};
    } else {
      y.include(y.hi * 1.05);
    }
    const PlotAxes a({kLeft, top + kPanelTitle, kPlotWidth, kPanelHeight}, x, y);
    svg.open("g", {{"class", "panel"}, {"id", heading ? "heading_error_vs_time" : "error_vs_distance"}});
    std::string title = heading ? "Heading error (track - truth, clockwise positive)" : "Horizontal position error";
    if (shade_truth_) title += "; background: the true context";
    panel_title(svg, top, title);
    if (shade_truth_) shade_true_contexts(svg, a, xv);
    a.draw(svg, heading ? "time (s)" : "distance walked (m)", heading ? "heading error (deg)" : "position error (m)");
    if (heading) {
      svg.element("line", {{"x1", num(a.box().left)}, {"y1", num(a.py(0))}, {"x2", num(a.box().left + a.box().width)},
                           {"y2", num(a.py(0))}, {"stroke", "#777"}, {"stroke-width", "1"}});
    }
    for (std::size_t i = 0; i < in_.tracks.size(); ++i) {
      std::vector<SvgPoint> pts;
      for (const auto& f : in_.tracks[i].truth->per_footfall) pts.push_back(a.at(xv(f), yv(f)));
      svg.element("polyline", {{"class", "error-series"}, {"data-track", std::to_string(i)},
                               {"points", SvgDocument::points(pts)}, {"fill", "none"}, {"stroke", track_colour(i)},
                               {"stroke-width", "1.5"}, {"stroke-linejoin", "round"}});
    }
    svg.close();
  }

  // Vertical bands over the steps that end in each true context (the first track's footfalls).
  template <typename X>
  void shade_true_contexts(SvgDocument& svg, const PlotAxes& a, X xv) {
    const auto& per = in_.tracks.front().truth->per_footfall;
    const auto runs = runs_of(per.size(), [&](std::size_t k) -> const std::string& { return per[k].context; });
    svg.open("g", {{"class", "truth-context"}, {"fill-opacity", "0.16"}});
    for (const auto& r : runs) {
      const double x0 = a.px(r.first > 0 ? xv(per[r.first - 1]) : a.x_range().lo);
      const double x1 = a.px(r.last + 1 == per.size() ? a.x_range().hi : xv(per[r.last]));
      svg.element("rect", {{"data-context", r.context}, {"x", num(x0)}, {"y", num(a.box().top)},
                           {"width", num(std::max(0.0, x1 - x0))}, {"height", num(a.box().height)},
                           {"fill", context_colour(r.context, s_.contexts)}});
    }
    svg.close();
  }

  const PlotInput& in_;
  TrackPlotSummary& s_;
  std::optional<PlotAxes> plan_;
  std::vector<LegendItem> legend_;
  std::vector<double> panel_tops_;
  bool shade_truth_ = false;
};

}  // namespace

std::string track_figures(const PlotTrack& t) {
  if (t.gcp) {
    const auto& g = *t.gcp;
    return "mean " + fmt("%.2f", g.mean_pct) + " % / max " + fmt("%.2f", g.max_pct) + " % of " + metres(g.distance_m) +
           ", end " + fmt("%.2f m", g.final_m);
  }
  if (t.truth) {
    const auto& g = *t.truth;
    return "mean " + fmt("%.2f", g.mean_pct) + " % / max " + fmt("%.2f", g.max_pct) + " % of " + metres(g.distance_m) +
           ", end " + fmt("%.2f m", g.final_m) + ", heading rms " + fmt("%.1f", g.heading_rms_deg) + "\u00B0";
  }
  return metres(t.loop.distance_m) + " walked, ends " + fmt("%.2f m", t.loop.end_to_start_m) + " from the start";
}

TrackPlot::TrackPlot(const PlotInput& input, const std::string& title) {
  for (const auto& t : input.tracks) summary_.tracks.push_back({t.label, 0, 0, track_figures(t)});
  Figure f(input, title, summary_);
  svg_ = f.draw();
}

std::string to_json(const TrackPlotSummary& s, const PlotInput& in, const std::string& output) {
  JsonWriter w;
  w.begin_object();
  write_json_provenance(w);
  w.field("command", "plot").field("output", output).field("title", s.title).field("width", s.width).field("height", s.height);
  w.field("truth", in.kind == TruthKind::gcp ? "gcp" : in.kind == TruthKind::simulation ? "simulation" : "none");
  w.field("truth_source", in.truth_source);
  w.key("panels").begin_array();
  for (const auto& p : s.panels) w.value(p);
  w.end_array().field("gcp_markers", s.gcp_markers).field("truth_points", s.truth_points);
  w.key("contexts").begin_array();
  for (const auto& c : s.contexts) w.value(c);
  w.end_array().key("legend").begin_array();
  for (const auto& l : s.legend) w.value(l);
  w.end_array().key("tracks").begin_array();
  for (std::size_t i = 0; i < in.tracks.size(); ++i) {
    const PlotTrack& t = in.tracks[i];
    w.begin_object().field("file", t.path).field("rows", t.rows.size()).field("points", s.tracks[i].points);
    w.field("context_bands", s.tracks[i].context_bands).field("figures", s.tracks[i].figures);
    auto errors = [&w](const auto& g) {
      w.field("distance_m", g.distance_m).field("mean_m", g.mean_m).field("max_m", g.max_m).field("final_m", g.final_m);
      w.field("mean_pct", g.mean_pct).field("max_pct", g.max_pct).field("final_pct", g.final_pct);
    };
    if (t.gcp) {
      errors(*t.gcp);
    } else if (t.truth) {
      errors(*t.truth);
      w.field("heading_rms_deg", t.truth->heading_rms_deg).field("heading_max_deg", t.truth->heading_max_deg);
    } else {
      w.field("distance_m", t.loop.distance_m);
    }
    w.field("end_to_start_m", t.loop.end_to_start_m).end_object();
  }
  w.end_array().end_object();
  return w.str();
}

}  // namespace pdrnav::plot
