#pragma once
// Private to the export layer: text from a track file or the command line made safe for XML
// and JSON. Names, sources and contexts are free text; a control byte or invalid UTF-8 would
// make the whole document unreadable (XML 1.0 forbids both, even escaped), so each becomes
// U+FFFD. Tab, newline and carriage return are kept. Numbers are written with a fixed count
// of decimals, whatever the C locale.
#include <charconv>
#include <string>
#include <string_view>

#include "pdrnav/common/printable.hpp"

namespace pdrnav::detail {

inline std::string map_text(std::string_view text) {
  static constexpr std::string_view kReplacement = "\xEF\xBF\xBD";
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_sequence_length(text.substr(i));
    const auto c = static_cast<unsigned char>(text[i]);
    // U+FFFE and U+FFFF are valid UTF-8 but not XML characters.
    const bool non_character = n == 3 && c == 0xEF && static_cast<unsigned char>(text[i + 1]) == 0xBF &&
                               static_cast<unsigned char>(text[i + 2]) >= 0xBE;
    if (n == 0 || non_character || (c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7F) {
      out += kReplacement;
      i += n == 0 ? 1 : n;
    } else {
      out.append(text.substr(i, n));
      i += n;
    }
  }
  return out;
}

// `v` with `decimals` digits after the point (9 for degrees: 0.1 mm; 4 for metres).
inline std::string map_number(double v, int decimals) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  return ec == std::errc{} ? std::string(buf, end) : std::string("0");
}

}  // namespace pdrnav::detail
