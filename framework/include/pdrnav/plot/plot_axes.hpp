#pragma once
// One panel's mapping from data to pixels, with "nice" tick steps (1, 2 or 5 times a power
// of ten), and its frame: grid, tick labels and axis titles. With equal_aspect() one data
// unit is the same number of pixels on both axes (a plan view: 1 m east = 1 m north).
#include <string>
#include <string_view>
#include <vector>

#include "pdrnav/plot/svg_document.hpp"

namespace pdrnav::plot {

// A closed data interval; empty() until something is included.
struct Range {
  double lo = 0.0;
  double hi = 0.0;
  bool set = false;

  void include(double v);
  bool empty() const { return !set; }
  double span() const { return hi - lo; }
};

// The plotting area in pixels (the frame; tick labels and titles go outside it).
struct PixelBox {
  double left = 0.0;
  double top = 0.0;
  double width = 0.0;
  double height = 0.0;
};

class PlotAxes {
 public:
  // x spans its range as given, y is widened to whole tick steps; about x_ticks / y_ticks
  // ticks. An empty or degenerate range is widened around its value first.
  PlotAxes(PixelBox box, Range x, Range y, int x_ticks = 8, int y_ticks = 4);

  // Equal scale on both axes in a box `width` wide: the height follows the data's aspect,
  // clamped to [min_height, max_height], and the other axis' range is widened (centred) to
  // fill the box. Both axes share one tick step, so the grid is square.
  static PlotAxes equal_aspect(double left, double top, double width, Range x, Range y,
                               double min_height, double max_height, int ticks = 8);

  double px(double x) const { return box_.left + (x - x_.lo) * sx_; }
  double py(double y) const { return box_.top + box_.height - (y - y_.lo) * sy_; }
  SvgPoint at(double x, double y) const { return {px(x), py(y)}; }

  const PixelBox& box() const { return box_; }
  const Range& x_range() const { return x_; }
  const Range& y_range() const { return y_; }
  double x_step() const { return x_step_; }
  double y_step() const { return y_step_; }
  double x_scale() const { return sx_; }  // pixels per data unit

  // Frame, grid lines at every tick, tick labels and the two axis titles.
  void draw(SvgDocument& svg, std::string_view x_title, std::string_view y_title) const;

  // 1, 2 or 5 times a power of ten, near span / ticks.
  static double nice_step(double span, int ticks);
  // The tick values in [lo, hi] (multiples of step).
  static std::vector<double> ticks_in(const Range& r, double step);
  // A tick value with as many decimals as the step needs ("0.5", "10", "-2.25").
  static std::string tick_label(double v, double step);

 private:
  PlotAxes() = default;
  void finish();

  PixelBox box_;
  Range x_, y_;
  double x_step_ = 1.0, y_step_ = 1.0;
  double sx_ = 1.0, sy_ = 1.0;
};

}  // namespace pdrnav::plot
