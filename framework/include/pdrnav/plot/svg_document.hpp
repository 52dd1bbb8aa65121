#pragma once
// A tiny SVG writer for pdrnav's figures: nested elements with attributes, text content, XML
// escaping and compact, locale-independent numbers. Nothing more (no layout, no styling).
//
//   SvgDocument svg(640, 480);
//   svg.open("g", {{"class", "grid"}});
//   svg.element("line", {{"x1", SvgDocument::number(10)}, ...});
//   svg.close();
//   std::string text = svg.finish();
//
// Misuse (close() with nothing open, writing after finish()) throws std::logic_error.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace pdrnav::plot {

// A point in pixels (SVG user units, y down).
struct SvgPoint {
  double x = 0.0;
  double y = 0.0;
};

class SvgDocument {
 public:
  using Attributes = std::vector<std::pair<std::string, std::string>>;

  SvgDocument(double width, double height);

  void open(std::string_view tag, const Attributes& attributes = {});
  void close();
  // A self-closing element.
  void element(std::string_view tag, const Attributes& attributes);
  // <text ...>content</text>, content escaped.
  void text(std::string_view content, const Attributes& attributes);
  // Closes what is still open and the root; returns the document.
  std::string finish();

  // Pixel coordinates to 0.01 px with trailing zeros dropped ("12.5", "-3", never "-0");
  // a non-finite value throws std::logic_error (it would make an invalid document).
  static std::string number(double v);
  // "x,y x,y ..." for a polyline's points attribute.
  static std::string points(const std::vector<SvgPoint>& pts);
  // &, <, >, " and ' as entities; control characters XML forbids and bytes that are not
  // UTF-8 become U+FFFD.
  static std::string escape(std::string_view s);

 private:
  void start_tag(std::string_view tag, const Attributes& attributes);
  void indent();

  std::string out_;
  std::vector<std::string> open_;
  bool finished_ = false;
};

}  // namespace pdrnav::plot
