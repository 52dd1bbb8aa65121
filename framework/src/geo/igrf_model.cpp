#include "pdrnav/geo/igrf_model.hpp"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Math.hpp>
#include <GeographicLib/SphericalHarmonic.hpp>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <stdexcept>
#include <tuple>

#include "pdrnav/common/error.hpp"

namespace pdrnav::geo {

namespace {

using GeographicLib::Math;
using GeographicLib::SphericalHarmonic;

constexpr int kMaxFileDegree = 30;  // far above any IGRF; guards against absurd rows

// GeographicLib's column-major layout: C(n, m) at m*N - m*(m-1)/2 + n; S omits the m = 0 column.
int c_index(int N, int n, int m) { return m * N - m * (m - 1) / 2 + n; }
int s_index(int N, int n, int m) { return c_index(N, n, m) - (N + 1); }
std::size_t c_size(int N) { return static_cast<std::size_t>((N + 1) * (N + 2) / 2); }
std::size_t s_size(int N) { return static_cast<std::size_t>(N * (N + 1) / 2); }

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

// from_chars: exact, locale-independent, and rejects trailing garbage.
bool parse_double(std::string_view s, double& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size() && std::isfinite(out);
}

bool parse_int(std::string_view s, int& out) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size();
}

std::string str(std::string_view s) { return std::string(s); }

std::string year_text(double y) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", y);
  return buf;
}

// Secular-variation span "2025-30" (or "2025-2030"): start and end years.
bool parse_sv_span(std::string_view s, double& start, double& end) {
  const std::size_t dash = s.find('-', 1);
  if (dash == std::string_view::npos) return false;
  int a = 0;
  int b = 0;
  const std::string_view tail = s.substr(dash + 1);
  if (!parse_int(s.substr(0, dash), a) || !parse_int(tail, b) || b < 0) return false;
  if (tail.size() == 2) {
    b += a / 100 * 100;
    if (b <= a) b += 100;
  } else if (tail.size() != 4) {
    return false;
  }
  start = a;
  end = b;
  return end > start;
}

struct Row {
  bool is_h = false;
  int n = 0;
  int m = 0;
  std::vector<double> values;  // one per epoch, then the secular variation
};

}  // namespace

IgrfModel IgrfModel::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open IGRF coefficient file");
  return read(in, path);
}

IgrfModel IgrfModel::read(std::istream& in, const std::string& name) {
  std::vector<double> epoch_years;
  double sv_start = 0;
  double sv_end = 0;
  bool have_header = false;
  std::vector<Row> rows;
  std::set<std::tuple<bool, int, int>> seen;
  int max_n = 0;

  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto tok = split(line);
    if (tok.empty() || tok[0].front() == '#' || tok[0] == "c/s") continue;  // comment, label line
    auto fail = [&](const std::string& what) { throw InputError(name, line_no, what); };

    if (tok[0] == "g/h") {
      if (have_header) fail("second 'g/h n m' header line");
      if (tok.size() < 5) fail("header needs at least one epoch and the secular-variation span");
      for (std::size_t i = 3; i + 1 < tok.size(); ++i) {
        double y = 0;
        if (!parse_double(tok[i], y)) fail("bad epoch '" + str(tok[i]) + "'");
        if (!epoch_years.empty() && y <= epoch_years.back())
          fail("epoch " + str(tok[i]) + " does not follow " + year_text(epoch_years.back()));
        epoch_years.push_back(y);
      }
      if (!parse_sv_span(tok.back(), sv_start, sv_end))
        fail("bad secular-variation span '" + str(tok.back()) + "' (expected e.g. 2025-30)");
      if (std::abs(sv_start - epoch_years.back()) > 1e-9)
        fail("secular variation starts at " + year_text(sv_start) + ", not at the last epoch " +
             year_text(epoch_years.back()));
      have_header = true;
      continue;
    }

    if (tok[0] != "g" && tok[0] != "h") fail("unexpected line (not a comment, header or g/h row)");
    if (!have_header) fail("coefficient row before the 'g/h n m' header line");
    const std::size_t expected = 3 + epoch_years.size() + 1;
    if (tok.size() != expected)
      fail("expected " + std::to_string(expected) + " fields (g/h, n, m, " +
           std::to_string(epoch_years.size()) + " epochs, SV), got " + std::to_string(tok.size()));
    Row row;
    row.is_h = tok[0] == "h";
    if (!parse_int(tok[1], row.n) || row.n < 1 || row.n > kMaxFileDegree)
      fail("bad degree n '" + str(tok[1]) + "'");
    if (!parse_int(tok[2], row.m) || row.m < 0 || row.m > row.n)
      fail("bad order m '" + str(tok[2]) + "' for degree " + std::to_string(row.n));
    if (row.is_h && row.m == 0) fail("h coefficient with m = 0");
    if (!seen.emplace(row.is_h, row.n, row.m).second)
      fail("duplicate coefficient " + str(tok[0]) + " " + str(tok[1]) + " " + str(tok[2]));
    for (std::size_t i = 3; i < tok.size(); ++i) {
      double v = 0;
      if (!parse_double(tok[i], v)) fail("bad number '" + str(tok[i]) + "' in field " + std::to_string(i + 1));
      row.values.push_back(v);
    }
    max_n = std::max(max_n, row.n);
    rows.push_back(std::move(row));
  }
  if (in.bad()) throw InputError(name, line_no, "read error");
  if (!have_header) throw InputError(name, 0, "no 'g/h n m <epochs> <SV span>' header line");
  if (rows.empty()) throw InputError(name, 0, "no coefficient rows");
  for (int n = 1; n <= max_n; ++n) {
    for (int m = 0; m <= n; ++m) {
      for (bool is_h : {false, true}) {
        if ((is_h && m == 0) || seen.count({is_h, n, m})) continue;
        throw InputError(name, 0, std::string("missing coefficient ") + (is_h ? "h " : "g ") +
                                      std::to_string(n) + " " + std::to_string(m));
      }
    }
  }

  IgrfModel model;
  model.max_degree_ = max_n;
  model.sv_end_year_ = sv_end;
  model.end_year_ = sv_end;
  const std::size_t k = epoch_years.size();
  auto blank = [&](double year) {
    Epoch e;
    e.year = year;
    e.c.assign(c_size(max_n), 0.0);
    e.s.assign(s_size(max_n), 0.0);
    return e;
  };
  for (double y : epoch_years) model.epochs_.push_back(blank(y));
  model.sv_ = blank(sv_start);
  for (const Row& r : rows) {
    for (std::size_t i = 0; i <= k; ++i) {
      Epoch& e = i < k ? model.epochs_[i] : model.sv_;
      const double v = r.values[i];
      if (r.is_h) {
        e.s[static_cast<std::size_t>(s_index(max_n, r.n, r.m))] = v;
      } else {
        e.c[static_cast<std::size_t>(c_index(max_n, r.n, r.m))] = v;
      }
      if (v != 0.0) e.degree = std::max(e.degree, r.n);
    }
  }
  // Extrapolation sums to the last epoch's degree (13), even though the SV stops at 8.
  model.sv_.degree = std::max(model.sv_.degree, model.epochs_.back().degree);
  // Grows GeographicLib's static square-root table now, so that later (possibly concurrent)
  // evaluations only read it.
  GeographicLib::SphericalEngine::RootTable(max_n);
  return model;
}

IgrfModel IgrfModel::extrapolated_to(double end_year) const {
  if (!std::isfinite(end_year) || end_year < sv_end_year_)
    throw std::invalid_argument("extrapolation end " + year_text(end_year) + " is before the secular variation's end " +
                                year_text(sv_end_year_));
  IgrfModel m = *this;
  m.end_year_ = end_year;
  return m;
}

void IgrfModel::check_date(double decimal_year) const {
  if (!std::isfinite(decimal_year) || decimal_year < first_year() || decimal_year > last_year())
    throw std::out_of_range("date " + year_text(decimal_year) + " is outside the IGRF model's span " +
                            year_text(first_year()) + " to " + year_text(last_year()));
}

int IgrfModel::degree_at(double decimal_year) const {
  check_date(decimal_year);
  if (decimal_year >= epochs_.back().year) return sv_.degree;
  const auto next = std::upper_bound(epochs_.begin(), epochs_.end(), decimal_year,
                                     [](double y, const Epoch& e) { return y < e.year; });
  // Zeros beyond an epoch's degree make this the same as summing the whole table, which is
  // what igrf14syn does from 1995 on (1995-2000 interpolates toward the degree-13 2000 model).
  return std::max(std::prev(next)->degree, next->degree);
}

int IgrfModel::coefficients_at(double decimal_year, std::vector<double>& c, std::vector<double>& s) const {
  const int degree = degree_at(decimal_year);
  c.resize(c_size(max_degree_));
  s.resize(s_size(max_degree_));
  if (decimal_year >= epochs_.back().year) {
    const Epoch& e = epochs_.back();
    const double dt = decimal_year - e.year;
    for (std::size_t i = 0; i < c.size(); ++i) c[i] = e.c[i] + dt * sv_.c[i];
    for (std::size_t i = 0; i < s.size(); ++i) s[i] = e.s[i] + dt * sv_.s[i];
    return degree;
  }
  const auto next = std::upper_bound(epochs_.begin(), epochs_.end(), decimal_year,
                                     [](double y, const Epoch& e) { return y < e.year; });
  const Epoch& a = *std::prev(next);
  const Epoch& b = *next;
  const double t = (decimal_year - a.year) / (b.year - a.year);
  for (std::size_t i = 0; i < c.size(); ++i) c[i] = (1 - t) * a.c[i] + t * b.c[i];
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = (1 - t) * a.s[i] + t * b.s[i];
  return degree;
}

void IgrfModel::field_ecef(double x_km, double y_km, double z_km, double decimal_year, double b[3]) const {
  std::vector<double> c;
  std::vector<double> s;
  const int degree = coefficients_at(decimal_year, c, s);
  // V = a * sum (a/r)^(n+1) (g cos + h sin) P_nm; GeographicLib's sum omits the leading a.
  const SphericalHarmonic harmonic(c, s, max_degree_, degree, degree, kReferenceRadiusKm,
                                   SphericalHarmonic::SCHMIDT);
  double gx = 0;
  double gy = 0;
  double gz = 0;
  // The Cartesian gradient is regular everywhere, the poles included, so no 1/sin(colat) appears.
  harmonic(x_km, y_km, z_km, gx, gy, gz);
  b[0] = -kReferenceRadiusKm * gx;
  b[1] = -kReferenceRadiusKm * gy;
  b[2] = -kReferenceRadiusKm * gz;
}

MagneticField IgrfModel::field_geocentric(double radius_km, double colatitude_deg, double longitude_deg,
                                          double decimal_year) const {
  if (!std::isfinite(radius_km) || radius_km <= 0)
    throw std::out_of_range("geocentric radius must be positive (km), got " + std::to_string(radius_km));
  if (!std::isfinite(colatitude_deg) || colatitude_deg < 0 || colatitude_deg > 180)
    throw std::out_of_range("colatitude must be in [0, 180] deg, got " + std::to_string(colatitude_deg));
  if (!std::isfinite(longitude_deg))
    throw std::out_of_range("longitude must be finite");
  check_date(decimal_year);
  double st = 0;
  double ct = 0;
  double sl = 0;
  double cl = 0;
  Math::sincosd(colatitude_deg, st, ct);  // exact at 0 and 90 deg
  Math::sincosd(longitude_deg, sl, cl);
  double b[3];
  field_ecef(radius_km * st * cl, radius_km * st * sl, radius_km * ct, decimal_year, b);
  // Local spherical axes from colatitude and longitude, not from the position vector, so
  // at a pole "north" is still defined: the direction along the meridian longitude_deg.
  const double north = -ct * cl * b[0] - ct * sl * b[1] + st * b[2];
  const double east = -sl * b[0] + cl * b[1];
  const double up = st * cl * b[0] + st * sl * b[1] + ct * b[2];
  return complete_field(north, east, -up);
}

MagneticField IgrfModel::field_geodetic(double latitude_deg, double longitude_deg, double height_m,
                                        double decimal_year) const {
  if (!std::isfinite(latitude_deg) || latitude_deg < -90 || latitude_deg > 90)
    throw std::out_of_range("latitude must be in [-90, 90] deg, got " + std::to_string(latitude_deg));
  if (!std::isfinite(longitude_deg) || !std::isfinite(height_m))
    throw std::out_of_range("longitude and height must be finite");
  check_date(decimal_year);
  // ECEF position and the ENU -> ECEF rotation at the geodetic point (M row-major, columns
  // east, north, up). Rotating B into these axes is the igrf14syn geocentric-to-geodetic
  // rotation of X and Z, without the intermediate angle.
  double x = 0;
  double y = 0;
  double z = 0;
  std::vector<double> M(9);
  GeographicLib::Geocentric::WGS84().Forward(latitude_deg, longitude_deg, height_m, x, y, z, M);
  double b[3];
  field_ecef(x / 1000, y / 1000, z / 1000, decimal_year, b);
  const double east = M[0] * b[0] + M[3] * b[1] + M[6] * b[2];
  const double north = M[1] * b[0] + M[4] * b[1] + M[7] * b[2];
  const double up = M[2] * b[0] + M[5] * b[1] + M[8] * b[2];
  return complete_field(north, east, -up);
}

MagneticField complete_field(double north_nT, double east_nT, double down_nT) {
  constexpr double kDeg = 180 / std::numbers::pi;
  MagneticField f;
  f.north_nT = north_nT;
  f.east_nT = east_nT;
  f.down_nT = down_nT;
  f.horizontal_nT = std::hypot(north_nT, east_nT);
  f.total_nT = std::hypot(f.horizontal_nT, down_nT);
  f.declination_deg = std::atan2(east_nT, north_nT) * kDeg;
  f.inclination_deg = std::atan2(down_nT, f.horizontal_nT) * kDeg;
  return f;
}

std::string locate_igrf_coefficients(const std::string& explicit_path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!explicit_path.empty()) {
    if (fs::is_regular_file(explicit_path, ec)) return explicit_path;
    throw ConfigError("IGRF coefficient file '" + explicit_path + "' not found");
  }
  if (const char* env = std::getenv("PDRNAV_IGRF_COEFFS"); env != nullptr && *env != '\0') {
    // Set but wrong is an error, not a silent fallback to another model.
    if (fs::is_regular_file(env, ec)) return env;
    throw ConfigError(std::string("IGRF coefficient file '") + env + "' (from PDRNAV_IGRF_COEFFS) not found");
  }
  const char* kName = "igrf14coeffs.txt";
  std::string looked;
  for (const fs::path& dir : {fs::path(PDRNAV_INSTALL_CONFIG_DIR "/geo"), fs::path(PDRNAV_SOURCE_CONFIG_DIR "/geo")}) {
    const fs::path candidate = dir / kName;
    if (fs::is_regular_file(candidate, ec)) return candidate.string();
    looked += (looked.empty() ? "" : ", ") + dir.string();
  }
  throw ConfigError(std::string("IGRF coefficient file ") + kName + " not found (looked in: " + looked +
                    "; set PDRNAV_IGRF_COEFFS or pass a path)");
}

double decimal_year(int year, int month, int day) {
  using namespace std::chrono;
  const bool in_range = year >= 1 && year <= 9999 && month >= 1 && month <= 12 && day >= 1 && day <= 31;
  const year_month_day ymd{std::chrono::year{year}, std::chrono::month{static_cast<unsigned>(in_range ? month : 1)},
                           std::chrono::day{static_cast<unsigned>(in_range ? day : 1)}};
  if (!in_range || !ymd.ok()) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "invalid date %04d-%02d-%02d", year, month, day);
    throw std::invalid_argument(buf);
  }
  const auto first = sys_days{std::chrono::year{year} / January / 1};
  const auto next = sys_days{std::chrono::year{year + 1} / January / 1};
  return year + static_cast<double>((sys_days{ymd} - first).count()) / static_cast<double>((next - first).count());
}

double decimal_year_from_iso_date(std::string_view date) {
  int y = 0;
  int m = 0;
  int d = 0;
  const bool shape = date.size() == 10 && date[4] == '-' && date[7] == '-' &&
                     std::all_of(date.begin(), date.end(), [](char ch) { return ch == '-' || (ch >= '0' && ch <= '9'); });
  if (!shape || !parse_int(date.substr(0, 4), y) || !parse_int(date.substr(5, 2), m) || !parse_int(date.substr(8, 2), d))
    throw std::invalid_argument("bad date '" + std::string(date) + "' (expected YYYY-MM-DD)");
  return decimal_year(y, m, d);
}

}  // namespace pdrnav::geo
