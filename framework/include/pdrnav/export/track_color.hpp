#pragma once
// A track's line colour on a map. People give "#rrggbb" (or a few names); KML wants
// aabbggrr (alpha first, then blue, green, red), GeoJSON's simplestyle "#rrggbb".
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace pdrnav {

class TrackColor {
 public:
  TrackColor() = default;
  TrackColor(std::uint8_t r, std::uint8_t g, std::uint8_t b) : r_(r), g_(g), b_(b) {}

  // "#rrggbb" (the # optional, hex digits in either case) or one of names(); throws
  // std::invalid_argument saying what is accepted.
  static TrackColor parse(std::string_view text);
  // The i-th colour of a fixed palette (ColorBrewer Set1: distinct on imagery and on paper),
  // repeating after palette_size().
  static TrackColor palette(std::size_t i);
  static std::size_t palette_size();
  // "red, orange, ...": the names parse() knows.
  static std::string names();

  std::string rgb_hex() const;  // "#rrggbb"
  std::string kml() const;      // "ffbbggrr", opaque

  bool operator==(const TrackColor&) const = default;

 private:
  std::uint8_t r_ = 0, g_ = 0, b_ = 0;
};

}  // namespace pdrnav
