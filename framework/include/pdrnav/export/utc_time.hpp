#pragma once
// UTC times for map formats (KML <when>, GPX <time>, GeoJSON properties): ISO 8601 text <->
// POSIX seconds (since 1970-01-01T00:00:00Z, leap seconds not counted, as every map tool does).
#include <string>
#include <string_view>

namespace pdrnav {

// "2026-12-15T09:30:00Z", with optional fractional seconds and a zone of Z or +HH:MM / -HH:MM
// (a time without a zone is refused: it would be local time, which this cannot know). Years
// 1900-9999. Throws std::invalid_argument saying what is expected.
double parse_utc_time(std::string_view text);

// "2026-12-15T09:30:01.250Z", to the millisecond. Throws std::out_of_range outside years 0-9999.
std::string format_utc_time(double posix_s);

}  // namespace pdrnav
