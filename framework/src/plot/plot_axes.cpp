#include "pdrnav/plot/plot_axes.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace pdrnav::plot {

namespace {

using A = SvgDocument::Attributes;
std::string num(double v) { return SvgDocument::number(v); }

// An empty or degenerate range as one unit around its value, so every mapping is finite.
Range usable(Range r) {
  if (r.empty()) return {0.0, 1.0, true};
  if (!(r.span() > 0.0)) {
    const double half = std::max(0.5, std::fabs(r.lo) * 0.05);
    return {r.lo - half, r.hi + half, true};
  }
  return r;
}

// Widened (centred) to `span`.
Range widened(const Range& r, double span) {
  const double mid = 0.5 * (r.lo + r.hi);
  return {mid - 0.5 * span, mid + 0.5 * span, true};
}

}  // namespace

void Range::include(double v) {
  if (!std::isfinite(v)) return;
  if (!set) {
    lo = hi = v;
    set = true;
  } else {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
}

double PlotAxes::nice_step(double span, int ticks) {
  if (!(span > 0.0) || !std::isfinite(span)) return 1.0;
  const double raw = span / std::max(1, ticks);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return mag * (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0);
}

std::vector<double> PlotAxes::ticks_in(const Range& r, double step) {
  std::vector<double> v;
  const double tol = step * 1e-9;  // a range end that is a tick up to rounding
  for (double k = std::ceil((r.lo - tol) / step); k * step <= r.hi + tol && v.size() < 1000; k += 1.0)
    v.push_back(k * step == 0.0 ? 0.0 : k * step);
  return v;
}

std::string PlotAxes::tick_label(double v, double step) {
  const int decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 6);
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  std::string s(buf, r.ptr);
  if (s.find_first_not_of("-0.") == std::string::npos) s.assign(1, '0');  // no "-0" (assign: GCC 12 -Wrestrict, PR 105329)
  return s;
}

PlotAxes::PlotAxes(PixelBox box, Range x, Range y, int x_ticks, int y_ticks) : box_(box) {
  x = usable(x);
  y = usable(y);
  x_step_ = nice_step(x.span(), x_ticks);
  y_step_ = nice_step(y.span(), y_ticks);
  // x (distance, time) spans the data exactly; y ends on ticks, so its top is labelled.
  x_ = x;
  y_ = {std::floor(y.lo / y_step_) * y_step_, std::ceil(y.hi / y_step_) * y_step_, true};
  finish();
}

PlotAxes PlotAxes::equal_aspect(double left, double top, double width, Range x, Range y, double min_height,
                                double max_height, int ticks) {
  x = usable(x);
  y = usable(y);
  // A margin so that nothing sits on the frame.
  const double pad = 0.04 * std::max(x.span(), y.span());
  x = {x.lo - pad, x.hi + pad, true};
  y = {y.lo - pad, y.hi + pad, true};
  PlotAxes a;
  double scale = width / x.span();
  double height = y.span() * scale;
  if (height > max_height) {
    height = max_height;
    scale = height / y.span();
    x = widened(x, width / scale);
  } else if (height < min_height) {
    height = min_height;
    y = widened(y, height / scale);
  }
  a.box_ = {left, top, width, height};
  a.x_ = x;
  a.y_ = y;
  a.x_step_ = a.y_step_ = nice_step(std::max(x.span(), y.span()), ticks);
  a.finish();
  return a;
}

void PlotAxes::finish() {
  sx_ = box_.width / x_.span();
  sy_ = box_.height / y_.span();
}

void PlotAxes::draw(SvgDocument& svg, std::string_view x_title, std::string_view y_title) const {
  const double right = box_.left + box_.width;
  const double bottom = box_.top + box_.height;
  const auto xt = ticks_in(x_, x_step_);
  const auto yt = ticks_in(y_, y_step_);
  svg.open("g", {{"class", "grid"}, {"stroke", "#e3e3e3"}, {"stroke-width", "1"}});
  for (double v : xt)
    svg.element("line", {{"x1", num(px(v))}, {"y1", num(box_.top)}, {"x2", num(px(v))}, {"y2", num(bottom)}});
  for (double v : yt)
    svg.element("line", {{"x1", num(box_.left)}, {"y1", num(py(v))}, {"x2", num(right)}, {"y2", num(py(v))}});
  svg.close();
  svg.element("rect", {{"class", "frame"},
                       {"x", num(box_.left)},
                       {"y", num(box_.top)},
                       {"width", num(box_.width)},
                       {"height", num(box_.height)},
                       {"fill", "none"},
                       {"stroke", "#555"},
                       {"stroke-width", "1"}});
  svg.open("g", {{"class", "tick-labels"}, {"font-size", "12"}, {"fill", "#333"}});
  for (double v : xt)
    svg.text(tick_label(v, x_step_), {{"x", num(px(v))}, {"y", num(bottom + 16)}, {"text-anchor", "middle"}});
  for (double v : yt)
    svg.text(tick_label(v, y_step_), {{"x", num(box_.left - 6)}, {"y", num(py(v) + 4)}, {"text-anchor", "end"}});
  svg.close();
  svg.text(x_title, {{"class", "axis-title"},
                     {"x", num(box_.left + 0.5 * box_.width)},
                     {"y", num(bottom + 36)},
                     {"text-anchor", "middle"},
                     {"font-size", "13"},
                     {"fill", "#222"}});
  const double yx = box_.left - 52;
  const double yy = box_.top + 0.5 * box_.height;
  svg.text(y_title, {{"class", "axis-title"},
                     {"x", num(yx)},
                     {"y", num(yy)},
                     {"text-anchor", "middle"},
                     {"font-size", "13"},
                     {"fill", "#222"},
                     {"transform", "rotate(-90 " + num(yx) + " " + num(yy) + ")"}});
}

}  // namespace pdrnav::plot
