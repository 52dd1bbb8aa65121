#pragma once
// The comma-separated option values of the geo layer (--site LAT,LON,ALT_M,DATE and
// --origin LAT,LON[,ALT_M]): split into fields and read each as a number, with messages that
// say which part is wrong. Private to framework/src/geo.
#include <charconv>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pdrnav::geo::detail {

inline std::vector<std::string_view> split_commas(std::string_view text) {
  std::vector<std::string_view> parts;
  for (std::size_t start = 0;;) {
    const std::size_t comma = text.find(',', start);
    parts.push_back(text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) return parts;
    start = comma + 1;
  }
}

// A whole field as a number (a leading '+' allowed, which from_chars rejects); throws
// std::invalid_argument "WHAT 'TEXT' is not a number".
inline double parse_number(std::string_view s, const char* what) {
  double v = 0.0;
  const char* first = s.data();
  if (!s.empty() && s.front() == '+') ++first;
  const auto [end, ec] = std::from_chars(first, s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size())
    throw std::invalid_argument(std::string(what) + " '" + std::string(s) + "' is not a number");
  return v;
}

}  // namespace pdrnav::geo::detail
