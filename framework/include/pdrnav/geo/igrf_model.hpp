#pragma once
// The International Geomagnetic Reference Field (IGRF-14) main field, evaluated from the
// official coefficient table (`igrf14coeffs.txt`, shipped in config/geo). See docs/geo.md.
//
//   const auto model = geo::IgrfModel::load(geo::locate_igrf_coefficients());
//   const auto b = model.field_geodetic(-31.9398, 115.9665, 0.0, 2025.62);
//   b.declination_deg;  // -1.49
//
// Dates are decimal years. Between two epochs the coefficients are interpolated linearly,
// after the last epoch they are extrapolated with the secular variation, exactly as the
// official igrf14syn does; dates outside [first epoch, end of the secular variation] throw
// (see extrapolated_to() to go further).
// The field is in nanotesla (the unit of the model and of every published value), not in
// the microtesla used inside the PDR core: convert at the point of use.
//
// An IgrfModel is immutable once loaded; evaluation is const and allocates a few hundred
// doubles per call.
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace pdrnav::geo {

// The field at one point, in the local frame of the input coordinates: for geodetic input
// north/east/down are relative to the WGS84 ellipsoid normal, for geocentric input to the
// sphere (the frame of the official test values).
struct MagneticField {
  double north_nT = 0;  // X
  double east_nT = 0;   // Y
  double down_nT = 0;   // Z
  double horizontal_nT = 0;    // H = |(X, Y)|
  double total_nT = 0;         // F = |(X, Y, Z)|
  double declination_deg = 0;  // D: east of true north, (-180, 180]
  double inclination_deg = 0;  // I: positive downwards, [-90, 90]
};

class IgrfModel {
 public:
  // Reference radius of the expansion (km), fixed by the IGRF definition.
  static constexpr double kReferenceRadiusKm = 6371.2;

  // Reads a coefficient table in the official layout (comment lines starting with '#', a
  // "c/s deg ord ..." label line, a "g/h n m <epochs...> <SV span YYYY-YY>" header, then one
  // "g|h n m <values...> <sv>" row per coefficient). Bad content throws InputError
  // "NAME:LINE: what"; a file that cannot be opened throws InputError "NAME: ...".
  static IgrfModel load(const std::string& path);
  static IgrfModel read(std::istream& in, const std::string& name);

  // Geodetic input: WGS84 latitude and longitude (degrees) and height above the ellipsoid
  // (metres). Throws std::out_of_range for a date outside the model's span, a latitude
  // outside [-90, 90] or a non-finite input.
  MagneticField field_geodetic(double latitude_deg, double longitude_deg, double height_m,
                               double decimal_year) const;
  // Geocentric input: radius (km), colatitude and east longitude (degrees). X/Y/Z are in the
  // spherical frame; at the poles X and Y are the limits along the meridian `longitude_deg`.
  MagneticField field_geocentric(double radius_km, double colatitude_deg, double longitude_deg,
                                 double decimal_year) const;

  // A copy that extrapolates the secular variation up to `end_year` instead of rejecting
  // dates after its span (igrf14syn computes, with a warning, up to 2035). The error of such
  // values grows by tens of nT per year; throws std::invalid_argument if end_year is earlier
  // than the span's end.
  IgrfModel extrapolated_to(double end_year) const;

  double first_year() const { return epochs_.front().year; }
  double last_year() const { return end_year_; }  // last accepted date
  double secular_variation_end() const { return sv_end_year_; }  // e.g. 2030 for "2025-30"
  int max_degree() const { return max_degree_; }
  // Degree summed at a date: the higher of the two bracketing epochs' degrees (10 before
  // 1995, 13 from 1995 on for IGRF-14, as in igrf14syn); higher terms are zero.
  int degree_at(double decimal_year) const;

 private:
  struct Epoch {
    double year = 0;
    int degree = 0;        // highest degree with a non-zero coefficient
    std::vector<double> c;  // g in GeographicLib's column-major layout (C00 = 0)
    std::vector<double> s;  // h, same layout without the m = 0 column
  };
  IgrfModel() = default;
  void check_date(double decimal_year) const;
  // Coefficients at a date (same layout as Epoch) and the degree to sum to.
  int coefficients_at(double decimal_year, std::vector<double>& c, std::vector<double>& s) const;
  // B (nT) in Earth-centred Earth-fixed Cartesian axes at a point given in km.
  void field_ecef(double x_km, double y_km, double z_km, double decimal_year, double b[3]) const;

  std::vector<Epoch> epochs_;
  Epoch sv_;  // secular variation after the last epoch, nT/yr
  double sv_end_year_ = 0;
  double end_year_ = 0;
  int max_degree_ = 0;
};

// North/east/down -> H, F, D, I.
MagneticField complete_field(double north_nT, double east_nT, double down_nT);

// Path of the IGRF coefficient table: `explicit_path` if not empty (it must exist), else
// $PDRNAV_IGRF_COEFFS, the installed share/pdrnav/config/geo/igrf14coeffs.txt, and the
// source tree's config/geo/igrf14coeffs.txt (for running from a build tree). Throws
// ConfigError naming where it looked.
std::string locate_igrf_coefficients(const std::string& explicit_path = "");

// Decimal year at 00:00 UTC of a calendar day: year + (day_of_year - 1) / days_in_year.
// Throws std::invalid_argument for an invalid date.
double decimal_year(int year, int month, int day);
// The same for "YYYY-MM-DD".
double decimal_year_from_iso_date(std::string_view date);

}  // namespace pdrnav::geo
