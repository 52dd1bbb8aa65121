#include "pdrnav/io/sensor_profile.hpp"

#include <Eigen/LU>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "pdrnav/common/error.hpp"
#include "pdrnav/common/printable.hpp"
#include "pdrnav/config/config_node.hpp"

namespace pdrnav {

namespace {

constexpr double kStandardGravity = 9.80665;  // m/s^2 per g (CGPM 1901)

bool all_digits(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

// A scalar is a 0-based index when it is a whole number, otherwise a header name.
SensorProfile::Column parse_column(const ConfigNode& node, bool has_header) {
  const std::string s = node.as_text();
  SensorProfile::Column c;
  if (all_digits(s)) {
    if (s.size() > 6) node.fail("", "column index " + s + " is too large");
    c.index = std::stoi(s);
  } else {
    if (s.empty()) node.fail("", "empty column name");
    if (!has_header) node.fail("", "column '" + printable(s) + "' is chosen by name, which needs header: true; use a 0-based index");
    c.name = s;
  }
  return c;
}

std::array<SensorProfile::Column, 3> parse_triple(const ConfigNode& columns, const std::string& key, bool has_header) {
  const ConfigNode list = columns.child(key);
  if (!list.is_sequence() || list.size() != 3)
    columns.fail(key, "expected a list of 3 columns (x, y, z), names or 0-based indices");
  std::array<SensorProfile::Column, 3> out;
  for (std::size_t i = 0; i < 3; ++i) out[i] = parse_column(list.element(i), has_header);
  return out;
}

// One element of `axes`: which signed sensor axis becomes this FLU axis.
Eigen::RowVector3d parse_axis(const ConfigNode& node) {
  const std::string text = node.as_text();
  std::string s = text;
  double sign = 1.0;
  if (!s.empty() && (s[0] == '-' || s[0] == '+')) {
    sign = s[0] == '-' ? -1.0 : 1.0;
    s.erase(0, 1);
  }
  Eigen::RowVector3d row = Eigen::RowVector3d::Zero();
  if (s == "x") row[0] = sign;
  else if (s == "y") row[1] = sign;
  else if (s == "z") row[2] = sign;
  else node.fail("", "'" + printable(text) + "' is not one of: x, y, z, -x, -y, -z");
  return row;
}

std::string axes_text(const Eigen::Matrix3d& m) {
  std::string out = "[";
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      if (m(r, c) == 0.0) continue;
      if (r > 0) out += ", ";
      out += m(r, c) < 0 ? "-" : "";
      out += static_cast<char>('x' + c);
    }
  }
  return out + "]";
}

// `axes` is either [x, -y, -z] (row i names the sensor axis that is FLU axis i) or a
// 3x3 rotation matrix whose rows are the FLU axes in sensor coordinates.
Eigen::Matrix3d parse_axes(const ConfigNode& root) {
  if (!root.has("axes"))
    root.fail("axes", "required mapping to FLU is missing; e.g. [x, y, z] for a sensor that is already x-forward, y-left, z-up");
  const ConfigNode axes = root.child("axes");
  if (!axes.is_sequence() || axes.size() != 3)
    root.fail("axes", "expected 3 signed axes such as [x, -y, -z], or a 3x3 rotation matrix");
  Eigen::Matrix3d m;
  const bool matrix = axes.element(0).is_sequence();
  for (std::size_t i = 0; i < 3; ++i) {
    const ConfigNode e = axes.element(i);
    if (matrix) {
      if (!e.is_sequence() || e.size() != 3) e.fail("", "expected a row of 3 numbers");
      for (std::size_t j = 0; j < 3; ++j) m(int(i), int(j)) = e.element(j).as_number();
    } else {
      m.row(int(i)) = parse_axis(e);
    }
  }
  if (!matrix) {
    std::string missing;
    for (int c = 0; c < 3; ++c)
      if (m.col(c).isZero()) missing += (missing.empty() ? "" : ", ") + std::string(1, char('x' + c));
    if (!missing.empty())
      root.fail("axes", axes_text(m) + " is not a signed permutation: each of x, y, z must appear exactly once (" +
                            missing + " missing)");
  } else if (!(m * m.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-6)) {
    root.fail("axes", "the matrix is not orthonormal (rows must be unit length and perpendicular)");
  }
  if (m.determinant() < 0)
    root.fail("axes", (matrix ? std::string("the matrix") : axes_text(m)) +
                          " is left-handed (determinant -1): it mirrors the sensor frame; flip the sign of one axis");
  return m;
}

double time_scale(const std::string& unit) {
  if (unit == "s") return 1.0;
  if (unit == "ms") return 1e-3;
  if (unit == "us") return 1e-6;
  return 1e-9;  // ns
}

double mag_scale(const std::string& unit) {
  if (unit == "uT") return 1.0;
  if (unit == "nT") return 1e-3;
  if (unit == "mG") return 0.1;  // 1 G = 100 uT
  return 100.0;                  // gauss
}

// Checked before anything else so that a misspelt key is reported as such, not as the
// required key it was meant to be.
void check_known_keys(const ConfigNode& node, const std::vector<std::string>& known) {
  for (const auto& k : node.keys()) {
    bool ok = false;
    for (const auto& n : known) ok = ok || n == k;
    if (!ok) {
      std::string list;
      for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
      node.fail(k, "unknown key (known: " + list + ")");
    }
  }
}

bool same_column(const SensorProfile::Column& a, const SensorProfile::Column& b) {
  return a.index >= 0 ? a.index == b.index : (b.index < 0 && a.name == b.name);
}

char parse_delimiter(const ConfigNode& root) {
  const std::string d = root.text("delimiter", ",");
  if (d == "tab" || d == "\t") return '\t';
  if (d == "," || d == ";" || d == "|") return d[0];
  root.fail("delimiter", "'" + printable(d) + "' is not one of: ',', ';', '|', tab");
}

}  // namespace

SensorProfile SensorProfile::canonical() {
  SensorProfile p;
  p.name = "canonical";
  p.has_header = true;
  p.time = Column{"t", -1};
  p.gyro[0].name = "gx";
  p.gyro[1].name = "gy";
  p.gyro[2].name = "gz";
  p.accel[0].name = "ax";
  p.accel[1].name = "ay";
  p.accel[2].name = "az";
  p.mag = std::array<Column, 3>{Column{"mx", -1}, Column{"my", -1}, Column{"mz", -1}};
  p.mag_optional = true;
  return p;
}

SensorProfile SensorProfile::load(const std::string& file) {
  return from_config(ConfigNode::load_file(file));
}

SensorProfile SensorProfile::from_config(const ConfigNode& node) {
  check_known_keys(node, {"name", "header", "delimiter", "columns", "time_unit", "rate_hz", "gyro_unit",
                          "accel_unit", "mag_unit", "axes", "gyro_range_deg_s",
                          "gyro_bias_deg_s", "accel_range_g", "mount_yaw_deg"});
  SensorProfile p;
  p.name = node.text("name", std::filesystem::path(node.file()).stem().string());
  p.has_header = node.boolean("header", true);
  p.delimiter = parse_delimiter(node);

  const ConfigNode columns = node.child("columns");
  if (!columns.is_map()) node.fail("columns", "expected a mapping with time, gyro, accel, mag");
  check_known_keys(columns, {"time", "gyro", "accel", "mag"});
  if (const auto t = columns.find_child("time")) p.time = parse_column(*t, p.has_header);
  const auto gyro = parse_triple(columns, "gyro", p.has_header);
  const auto accel = parse_triple(columns, "accel", p.has_header);
  for (int i = 0; i < 3; ++i) {
    p.gyro[i] = gyro[std::size_t(i)];
    p.accel[i] = accel[std::size_t(i)];
  }
  if (columns.has("mag")) p.mag = parse_triple(columns, "mag", p.has_header);
  columns.reject_unknown_keys();

  // Every channel must read its own column: a repeated one is always a copy-paste slip.
  std::vector<std::pair<std::string, Column>> used;
  if (p.time) used.emplace_back("time", *p.time);
  for (std::size_t i = 0; i < 3; ++i) used.emplace_back("gyro[" + std::to_string(i) + "]", gyro[i]);
  for (std::size_t i = 0; i < 3; ++i) used.emplace_back("accel[" + std::to_string(i) + "]", accel[i]);
  if (p.mag)
    for (std::size_t i = 0; i < 3; ++i) used.emplace_back("mag[" + std::to_string(i) + "]", (*p.mag)[i]);
  for (std::size_t i = 0; i < used.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (same_column(used[i].second, used[j].second))
        columns.fail(used[i].first.substr(0, used[i].first.find('[')),
                     "columns." + used[i].first + " reads the same column as columns." + used[j].first);

  // Units are required: a silent default would turn deg/s into rad/s without a trace.
  auto parse_rate = [&node] {
    const double rate = node.number("rate_hz", 0.0, 0.0, 1e6);
    if (rate <= 0.0) node.fail("rate_hz", "must be positive");
    return rate;
  };
  if (p.time) {
    if (!node.has("time_unit")) node.fail("time_unit", "required with a time column: one of s, ms, us, ns, samples");
    const std::string unit = node.choice("time_unit", "s", {"s", "ms", "us", "ns", "samples"});
    p.time_is_sample_index = unit == "samples";
    if (p.time_is_sample_index) {
      // An index is a clock only through the rate it was sampled at.
      if (!node.has("rate_hz"))
        node.fail("time_unit", "samples needs rate_hz (the device's fixed sample rate in Hz): t = index / rate_hz");
      p.rate_hz = parse_rate();
    } else {
      p.time_to_s = time_scale(unit);
      if (node.has("rate_hz"))
        node.fail("rate_hz", "only used without a time column or with time_unit: samples; remove it or columns.time");
    }
  } else {
    if (node.has("time_unit")) node.fail("time_unit", "there is no time column (columns.time) to apply it to");
    if (!node.has("rate_hz")) node.fail("rate_hz", "required when there is no time column (columns.time)");
    p.rate_hz = parse_rate();
  }
  if (!node.has("gyro_unit")) node.fail("gyro_unit", "required: one of rad/s, deg/s");
  p.gyro_to_rad_s = node.choice("gyro_unit", "rad/s", {"rad/s", "deg/s"}) == "deg/s" ? std::numbers::pi / 180.0 : 1.0;
  p.gyro_range_rad_s = node.number("gyro_range_deg_s", 0.0, 0.0, 1e5) * std::numbers::pi / 180.0;
  p.gyro_bias_rad_s = node.number("gyro_bias_deg_s", 0.0, 0.0, 100.0) * std::numbers::pi / 180.0;
  if (!node.has("accel_unit")) node.fail("accel_unit", "required: one of m/s^2, g");
  p.accel_to_m_s2 = node.choice("accel_unit", "m/s^2", {"m/s^2", "g"}) == "g" ? kStandardGravity : 1.0;
  // In g whatever accel_unit says, as datasheets give it.
  p.accel_range_mps2 = node.number("accel_range_g", 0.0, 0.0, 1e4) * kStandardGravity;
  if (node.find_child("mount_yaw_deg"))  // marks it read even when null (then: unknown)
    p.mount_yaw_rad = node.number("mount_yaw_deg", 0.0, -180.0, 180.0) * std::numbers::pi / 180.0;
  if (p.mag) {
    if (!node.has("mag_unit")) node.fail("mag_unit", "required with mag columns: one of uT, nT, gauss, mG");
    p.mag_to_uT = mag_scale(node.choice("mag_unit", "uT", {"uT", "nT", "gauss", "mG"}));
  } else if (node.has("mag_unit")) {
    node.fail("mag_unit", "there are no mag columns (columns.mag) to apply it to");
  }
  p.axes_to_flu = parse_axes(node);
  node.reject_unknown_keys();
  return p;
}

}  // namespace pdrnav
