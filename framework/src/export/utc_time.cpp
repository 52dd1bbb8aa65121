#include "pdrnav/export/utc_time.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace pdrnav {

namespace {

// Exactly `digits` decimal digits at text[at].
int digits_at(std::string_view text, std::size_t at, std::size_t digits, bool& ok) {
  int v = 0;
  if (at + digits > text.size()) {
    ok = false;
    return 0;
  }
  for (std::size_t i = at; i < at + digits; ++i) {
    if (text[i] < '0' || text[i] > '9') ok = false;
  }
  if (ok) std::from_chars(text.data() + at, text.data() + at + digits, v);
  return v;
}

}  // namespace

double parse_utc_time(std::string_view text) {
  // Appended, not "'" + string: GCC 12 warns falsely on that (-Wrestrict, PR 105329).
  std::string what(1, '\'');
  what.append(text).append("' is not an ISO 8601 UTC time like 2026-12-15T09:30:00Z (zone Z or +HH:MM)");
  const std::invalid_argument bad(what);
  bool ok = text.size() >= 20;
  const int year = digits_at(text, 0, 4, ok), month = digits_at(text, 5, 2, ok), day = digits_at(text, 8, 2, ok);
  const int hour = digits_at(text, 11, 2, ok), minute = digits_at(text, 14, 2, ok), second = digits_at(text, 17, 2, ok);
  if (!ok || text[4] != '-' || text[7] != '-' || (text[10] != 'T' && text[10] != 't') || text[13] != ':' ||
      text[16] != ':')
    throw bad;
  std::size_t at = 19;
  double fraction = 0.0;
  if (at < text.size() && text[at] == '.') {
    const std::size_t start = ++at;
    while (at < text.size() && text[at] >= '0' && text[at] <= '9') ++at;
    if (at == start || at - start > 9) throw bad;
    double digits = 0.0;
    std::from_chars(text.data() + start, text.data() + at, digits);
    fraction = digits / std::pow(10.0, static_cast<double>(at - start));
  }
  int offset_min = 0;
  const std::string_view zone = text.substr(at);
  if (zone == "Z" || zone == "z") {
  } else if (zone.size() == 6 && (zone[0] == '+' || zone[0] == '-') && zone[3] == ':') {
    const int oh = digits_at(zone, 1, 2, ok), om = digits_at(zone, 4, 2, ok);
    if (!ok || oh > 23 || om > 59) throw bad;
    offset_min = (zone[0] == '-' ? -1 : 1) * (oh * 60 + om);
  } else {
    throw bad;
  }
  using namespace std::chrono;
  const year_month_day date{std::chrono::year(year), std::chrono::month(static_cast<unsigned>(month)),
                            std::chrono::day(static_cast<unsigned>(day))};
  // 60 is a leap second: POSIX time does not count it, so it reads as the next minute's 0.
  if (!date.ok() || year < 1900 || hour > 23 || minute > 59 || second > 60) throw bad;
  const double days = static_cast<double>(sys_days(date).time_since_epoch().count());
  return days * 86400.0 + hour * 3600.0 + minute * 60.0 + second + fraction - offset_min * 60.0;
}

std::string format_utc_time(double posix_s) {
  using namespace std::chrono;
  if (!std::isfinite(posix_s)) throw std::out_of_range("time is not finite");
  // Whole milliseconds first, so 59.9996 s rounds up into the next minute, never to "60.000".
  const double ms_total = std::round(posix_s * 1000.0);
  const double days = std::floor(ms_total / 86400000.0);
  if (days < -719528.0 || days > 2932896.0) throw std::out_of_range("time outside the years 0-9999");
  const long long ms_of_day = static_cast<long long>(ms_total - days * 86400000.0);
  const year_month_day date{sys_days{std::chrono::days{static_cast<long long>(days)}}};
  char buf[96];  // room for any int, so the compiler sees no truncation
  std::snprintf(buf, sizeof buf, "%04d-%02u-%02uT%02lld:%02lld:%02lld.%03lldZ", static_cast<int>(date.year()),
                static_cast<unsigned>(date.month()), static_cast<unsigned>(date.day()), ms_of_day / 3600000,
                ms_of_day / 60000 % 60, ms_of_day / 1000 % 60, ms_of_day % 1000);
  return buf;
}

}  // namespace pdrnav
