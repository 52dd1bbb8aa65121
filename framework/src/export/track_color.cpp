#include "pdrnav/export/track_color.hpp"

#include <array>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <stdexcept>

namespace pdrnav {

namespace {

struct Named {
  const char* name;
  TrackColor color;
};

// The palette's colours first (in palette order), then the usual extremes.
const std::array<Named, 11>& named_colors() {
  static const std::array<Named, 11> kNamed = {{
      {"red", {0xe4, 0x1a, 0x1c}},
      {"blue", {0x37, 0x7e, 0xb8}},
      {"green", {0x4d, 0xaf, 0x4a}},
      {"purple", {0x98, 0x4e, 0xa3}},
      {"orange", {0xff, 0x7f, 0x00}},
      {"yellow", {0xff, 0xff, 0x33}},
      {"brown", {0xa6, 0x56, 0x28}},
      {"pink", {0xf7, 0x81, 0xbf}},
      {"cyan", {0x00, 0xff, 0xff}},
      {"white", {0xff, 0xff, 0xff}},
      {"black", {0x00, 0x00, 0x00}},
  }};
  return kNamed;
}

constexpr std::size_t kPaletteSize = 8;

}  // namespace

TrackColor TrackColor::parse(std::string_view text) {
  std::string lower;
  for (char c : text) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const Named& n : named_colors())
    if (lower == n.name) return n.color;
  std::string_view hex = lower;
  if (!hex.empty() && hex.front() == '#') hex.remove_prefix(1);
  bool ok = hex.size() == 6;
  std::array<std::uint8_t, 3> rgb{};
  for (std::size_t i = 0; ok && i < 3; ++i) {
    const char* first = hex.data() + 2 * i;
    if (!std::isxdigit(static_cast<unsigned char>(first[0])) || !std::isxdigit(static_cast<unsigned char>(first[1]))) {
      ok = false;
      break;
    }
    std::from_chars(first, first + 2, rgb[i], 16);
  }
  if (!ok)
    throw std::invalid_argument("colour '" + std::string(text) + "': expected #rrggbb (hex) or one of " + names());
  return {rgb[0], rgb[1], rgb[2]};
}

TrackColor TrackColor::palette(std::size_t i) { return named_colors()[i % kPaletteSize].color; }

std::size_t TrackColor::palette_size() { return kPaletteSize; }

std::string TrackColor::names() {
  std::string out;
  for (const Named& n : named_colors()) out += (out.empty() ? "" : ", ") + std::string(n.name);
  return out;
}

// snprintf, not "#" + string: GCC 12 warns falsely on that (-Wrestrict, PR 105329).
std::string TrackColor::rgb_hex() const {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", r_, g_, b_);
  return buf;
}

std::string TrackColor::kml() const {
  char buf[9];
  std::snprintf(buf, sizeof buf, "ff%02x%02x%02x", b_, g_, r_);
  return buf;
}

}  // namespace pdrnav
