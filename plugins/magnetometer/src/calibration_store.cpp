#include "pdrnav/magnetometer/calibration_store.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <yaml-cpp/yaml.h>

#include "pdrnav/common/printable.hpp"

namespace pdrnav::magnetometer {

namespace {

// ---- writing -------------------------------------------------------------------------

std::string num(double v) {
  if (!std::isfinite(v)) throw std::runtime_error("calibration has a non-finite value");
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 12);
  return std::string(buf, r.ptr);
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\x%02x", c);
      out += esc;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

template <typename M>
std::string matrix(const M& m) {
  std::string s = "[";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    s += r ? ", [" : "[";
    for (Eigen::Index c = 0; c < m.cols(); ++c) s += (c ? ", " : "") + num(m(r, c));
    s += "]";
  }
  return s + "]";
}

std::string hex32(unsigned long v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%08lx", v & 0xFFFFFFFFUL);
  return buf;
}

unsigned long crc_of(const std::string& text) {
  return crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(text.data()), static_cast<uInt>(text.size()));
}

std::string errno_text() { return std::strerror(errno); }

// ---- reading -------------------------------------------------------------------------

// A message for the caller; thrown only inside load_calibration and caught there.
struct Corrupt {
  std::string why;
};

YAML::Node need(const YAML::Node& parent, const char* key, const std::string& path) {
  const YAML::Node n = parent[key];
  if (!n) throw Corrupt{"missing field " + path + key};
  return n;
}

double number(const YAML::Node& n, const std::string& name) {
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw Corrupt{name + ": not a number"};
  }
  if (!std::isfinite(v)) throw Corrupt{name + ": not a finite number"};
  return v;
}

double field(const YAML::Node& parent, const char* key, const std::string& path = "") {
  return number(need(parent, key, path), path + key);
}

template <int R, int C>
Eigen::Matrix<double, R, C> read_matrix(const YAML::Node& parent, const char* key) {
  const YAML::Node n = need(parent, key, "");
  const std::string shape = std::to_string(R) + "x" + std::to_string(C);
  if (!n.IsSequence() || n.size() != static_cast<std::size_t>(R)) throw Corrupt{std::string(key) + ": not a " + shape + " matrix"};
  Eigen::Matrix<double, R, C> m;
  for (int r = 0; r < R; ++r) {
    const YAML::Node row = n[r];
    if (!row.IsSequence() || row.size() != static_cast<std::size_t>(C)) throw Corrupt{std::string(key) + ": not a " + shape + " matrix"};
    for (int c = 0; c < C; ++c) m(r, c) = number(row[c], std::string(key) + "[" + std::to_string(r) + "][" + std::to_string(c) + "]");
  }
  return m;
}

// A whole number in [0, max of T] (and below 2^53, where a double is exact), checked before
// the cast: converting 1e30 to an integer is undefined behaviour.
template <typename T>
T count(const YAML::Node& stats, const char* key) {
  const std::string name = std::string("stats.") + key;
  const double v = number(need(stats, key, "stats."), name);
  const double max = std::min(9007199254740992.0, static_cast<double>(std::numeric_limits<T>::max()));
  if (!(v >= 0.0 && v <= max) || v != std::floor(v)) throw Corrupt{name + ": not a count"};
  return static_cast<T>(v);
}

StoredCalibration parse_payload(const YAML::Node& root) {
  StoredCalibration v;
  MagnetometerCalibration& c = v.calibration;
  const YAML::Node made = need(root, "made", "");
  v.origin.data_t_start_s = field(made, "data_t_start_s", "made.");
  v.origin.data_t_end_s = field(made, "data_t_end_s", "made.");
  v.origin.source = need(made, "source", "made.").as<std::string>();
  v.origin.levelled_input = need(made, "levelled_input", "made.").as<bool>();
  if (const YAML::Node site = made["site"]) {
    // lat_deg/lon_deg/alt_m, the spelling of every site; pdrnav 0.1 wrote latitude_deg, ...
    const bool old_spelling = site["latitude_deg"] && !site["lat_deg"];
    v.origin.site = CalibrationSite{field(site, old_spelling ? "latitude_deg" : "lat_deg", "made.site."),
                                    field(site, old_spelling ? "longitude_deg" : "lon_deg", "made.site."),
                                    field(site, old_spelling ? "altitude_m" : "alt_m", "made.site.")};
  }
  c.misalignment = read_matrix<3, 3>(root, "misalignment");
  const YAML::Node h = need(root, "hard_iron_uT", "");
  if (!h.IsSequence() || h.size() != 2) throw Corrupt{"hard_iron_uT: not a 2-vector"};
  c.hard_iron_uT = {number(h[0], "hard_iron_uT[0]"), number(h[1], "hard_iron_uT[1]")};
  c.soft_iron_correction = read_matrix<2, 2>(root, "soft_iron_correction");
  c.vertical_offset_uT = field(root, "vertical_offset_uT");
  c.field_radius_uT = field(root, "field_radius_uT");
  const YAML::Node st = need(root, "stats", "");
  FitStatistics& s = c.stats;
  s.points = count<std::size_t>(st, "points");
  // Written since the full-rate background calibration; older files: one point per footfall.
  if (st["footfalls"]) s.footfalls = count<std::size_t>(st, "footfalls");
  s.plane_rms_uT = field(st, "plane_rms_uT", "stats.");
  s.ellipse_rms_uT = field(st, "ellipse_rms_uT", "stats.");
  s.plane_sigma_uT = field(st, "plane_sigma_uT", "stats.");
  s.ellipse_sigma_uT = field(st, "ellipse_sigma_uT", "stats.");
  s.outlier_fraction = field(st, "outlier_fraction", "stats.");
  s.misalignment_rad = field(st, "misalignment_rad", "stats.");
  s.axis_ratio = field(st, "axis_ratio", "stats.");
  s.max_azimuth_gap_rad = field(st, "max_azimuth_gap_rad", "stats.");
  s.in_plane_ratio = field(st, "in_plane_ratio", "stats.");
  s.solver_iterations = count<int>(st, "solver_iterations");
  s.converged = need(st, "converged", "stats.").as<bool>();
  return v;
}

std::string number_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 6);
  return std::string(buf, r.ptr);
}

// The whole file, refusing what is not a regular file before reading: open with O_NONBLOCK
// (a FIFO would block the open), then fstat the descriptor that is read (no TOCTOU).
// ENOENT is "missing"; other failures throw Corrupt.
std::optional<std::string> read_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    if (errno == ENOENT) return std::nullopt;
    throw Corrupt{"cannot be read: " + errno_text()};
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw Corrupt{"cannot be read: " + errno_text()};
  if (!S_ISREG(st.st_mode)) throw Corrupt{S_ISDIR(st.st_mode) ? "is a directory" : "not a regular file"};
  std::string text;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw Corrupt{"cannot be read: " + errno_text()};
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > kMaxCalibrationFileBytes)
      throw Corrupt{"larger than " + std::to_string(kMaxCalibrationFileBytes >> 10) + " KiB: not a calibration file"};
  }
  return text;
}

// Where a write to `path` must go so a symbolic link stays a link: the end of its chain.
std::filesystem::path write_target(const std::string& path) {
  namespace fs = std::filesystem;
  fs::path p(path);
  for (int hops = 0; hops < 40; ++hops) {  // 40: the kernel's own limit (ELOOP)
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec))) return p;
    const fs::path next = fs::read_symlink(p, ec);
    if (ec) throw std::runtime_error(path + ": cannot read the symbolic link: " + ec.message());
    p = next.is_absolute() ? next : p.parent_path() / next;
  }
  throw std::runtime_error(path + ": too many levels of symbolic links");
}

}  // namespace

std::string implausibility(const MagnetometerCalibration& c, const PlausibilityLimits& l) {
  const auto uT = [](double v) { return number_text(v) + " uT"; };
  if (!c.misalignment.allFinite() || !c.hard_iron_uT.allFinite() || !c.soft_iron_correction.allFinite() ||
      !std::isfinite(c.vertical_offset_uT) || !std::isfinite(c.field_radius_uT))
    return "a value is not finite";
  const double rot_error = (c.misalignment.transpose() * c.misalignment - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (rot_error > l.max_misalignment_error || c.misalignment.determinant() < 0.0)
    return "misalignment is not a rotation (|M^T M - I| = " + number_text(rot_error) + ")";
  if (c.hard_iron_uT.norm() > l.max_hard_iron_uT)
    return "hard_iron_uT " + uT(c.hard_iron_uT.norm()) + " is beyond any magnetometer's range (limit " +
           uT(l.max_hard_iron_uT) + ")";
  if (std::abs(c.vertical_offset_uT) > l.max_hard_iron_uT)
    return "vertical_offset_uT " + uT(c.vertical_offset_uT) + " is beyond any magnetometer's range (limit " +
           uT(l.max_hard_iron_uT) + ")";
  if (!(c.field_radius_uT >= l.min_field_radius_uT && c.field_radius_uT <= l.max_field_radius_uT))
    return "field_radius_uT " + uT(c.field_radius_uT) + " is not an Earth field (plausible: " +
           number_text(l.min_field_radius_uT) + " to " + uT(l.max_field_radius_uT) + ")";
  // The correction is M^(1/2) scaled (symmetric positive definite), so its singular values
  // are its eigenvalues: the scale along each ellipse axis.
  const Eigen::Matrix2d& s = c.soft_iron_correction;
  if (std::abs(s(0, 1) - s(1, 0)) > 1e-6 * s.norm() || s.determinant() <= 0.0 || s.trace() <= 0.0)
    return "soft_iron_correction is not symmetric positive definite";
  const Eigen::Vector2d sv = Eigen::JacobiSVD<Eigen::Matrix2d>(s).singularValues();
  if (sv(1) < l.min_soft_iron_scale || sv(0) > l.max_soft_iron_scale)
    return "soft_iron_correction scales by " + number_text(sv(1)) + " to " + number_text(sv(0)) + " (plausible: " +
           number_text(l.min_soft_iron_scale) + " to " + number_text(l.max_soft_iron_scale) + ")";
  if (sv(0) > l.max_soft_iron_condition * sv(1))
    return "soft_iron_correction has axis ratio " + number_text(sv(0) / sv(1)) + " (limit " +
           number_text(l.max_soft_iron_condition) + ")";
  const FitStatistics& st = c.stats;
  if (st.points < l.min_points || st.points > l.max_points)
    return "stats.points " + std::to_string(st.points) + " outside [" + std::to_string(l.min_points) + ", " +
           std::to_string(l.max_points) + "]";
  if (st.footfalls > st.points) return "stats.footfalls " + std::to_string(st.footfalls) + " exceeds stats.points";
  if (st.solver_iterations < 0 || st.solver_iterations > l.max_solver_iterations)
    return "stats.solver_iterations " + std::to_string(st.solver_iterations) + " out of range";
  // What heading_sigma_rad() and the keep-better rule read: a negative spread would win forever.
  if (!(st.plane_rms_uT >= 0.0 && st.ellipse_rms_uT >= 0.0 && st.plane_sigma_uT >= 0.0 && st.ellipse_sigma_uT >= 0.0))
    return "a stats residual is negative";
  if (!(st.outlier_fraction >= 0.0 && st.outlier_fraction <= 1.0) || !(st.in_plane_ratio >= 0.0 && st.in_plane_ratio <= 1.0))
    return "stats.outlier_fraction or stats.in_plane_ratio outside [0, 1]";
  constexpr double kTwoPi = 6.283185307179586;
  if (!(st.max_azimuth_gap_rad >= 0.0 && st.max_azimuth_gap_rad <= kTwoPi + 1e-9) ||
      !(st.misalignment_rad >= 0.0 && st.misalignment_rad <= kTwoPi / 2 + 1e-9) || !(st.axis_ratio >= 1.0 - 1e-9))
    return "stats angles or axis_ratio out of range";
  return "";
}

std::string canonical_payload(const StoredCalibration& v) {
  const MagnetometerCalibration& c = v.calibration;
  const FitStatistics& s = c.stats;
  std::ostringstream o;
  o << "format: " << kCalibrationFormat << "\n"
    << "version: " << kCalibrationVersion << "\n"
    << "made:\n"
    << "  data_t_start_s: " << num(v.origin.data_t_start_s) << "\n"
    << "  data_t_end_s: " << num(v.origin.data_t_end_s) << "\n"
    << "  source: " << quoted(v.origin.source) << "\n"
    << "  levelled_input: " << (v.origin.levelled_input ? "true" : "false") << "\n";
  if (v.origin.site)
    o << "  site: {lat_deg: " << num(v.origin.site->latitude_deg) << ", lon_deg: "
      << num(v.origin.site->longitude_deg) << ", alt_m: " << num(v.origin.site->altitude_m) << "}\n";
  o << "misalignment: " << matrix(c.misalignment) << "\n"
    << "hard_iron_uT: [" << num(c.hard_iron_uT.x()) << ", " << num(c.hard_iron_uT.y()) << "]\n"
    << "soft_iron_correction: " << matrix(c.soft_iron_correction) << "\n"
    << "vertical_offset_uT: " << num(c.vertical_offset_uT) << "\n"
    << "field_radius_uT: " << num(c.field_radius_uT) << "\n"
    << "stats:\n"
    << "  points: " << s.points << "\n";
  // Only when known, so a file written before the key existed still checks.
  if (s.footfalls > 0) o << "  footfalls: " << s.footfalls << "\n";
  o << "  plane_rms_uT: " << num(s.plane_rms_uT) << "\n"
    << "  ellipse_rms_uT: " << num(s.ellipse_rms_uT) << "\n"
    << "  plane_sigma_uT: " << num(s.plane_sigma_uT) << "\n"
    << "  ellipse_sigma_uT: " << num(s.ellipse_sigma_uT) << "\n"
    << "  outlier_fraction: " << num(s.outlier_fraction) << "\n"
    << "  misalignment_rad: " << num(s.misalignment_rad) << "\n"
    << "  axis_ratio: " << num(s.axis_ratio) << "\n"
    << "  max_azimuth_gap_rad: " << num(s.max_azimuth_gap_rad) << "\n"
    << "  in_plane_ratio: " << num(s.in_plane_ratio) << "\n"
    << "  solver_iterations: " << s.solver_iterations << "\n"
    << "  converged: " << (s.converged ? "true" : "false") << "\n";
  return o.str();
}

void save_calibration(const std::string& path, const StoredCalibration& value, const SaveOptions& options) {
  std::string payload;
  try {
    payload = canonical_payload(value);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  std::string text =
      "# pdrnav magnetometer calibration (docs/formats.md). The checksum covers every value:\n"
      "# a hand edit makes the file corrupt.\n";
  text += payload;
  text += "checksum: \"";
  text += hex32(crc_of(payload));
  text += "\"\n";

  namespace fs = std::filesystem;
  // Written next to and renamed onto the link's target: renaming onto the link itself would
  // replace it with a plain file.
  const fs::path target = write_target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  // Same directory as the target, so rename() is atomic (no cross-device move).
  std::string name = ".";
  name += target.filename().string();
  name += ".tmp.XXXXXX";
  std::string tmpl = (dir / name).string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) throw std::runtime_error(path + ": cannot create a temporary file: " + errno_text());
  auto fail = [&](const std::string& why) {
    ::close(fd);
    ::unlink(tmpl.c_str());
    throw std::runtime_error(path + ": " + why);
  };
  std::size_t limit = text.size();
  if (options.simulate_crash_after_bytes) limit = std::min(limit, *options.simulate_crash_after_bytes);
  for (std::size_t done = 0; done < limit;) {
    const ssize_t n = ::write(fd, text.data() + done, limit - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write failed: " + errno_text());
    }
    done += static_cast<std::size_t>(n);
  }
  if (options.simulate_crash_after_bytes) {
    ::close(fd);  // the process "died": the partial temporary file stays, like after a crash
    throw std::runtime_error(path + ": simulated crash after " + std::to_string(limit) + " bytes");
  }
  // mkstemp makes 0600; a calibration is not secret.
  if (::fchmod(fd, 0644) != 0) fail("chmod failed: " + errno_text());
  if (::fsync(fd) != 0) fail("fsync failed: " + errno_text());
  if (::close(fd) != 0) {
    ::unlink(tmpl.c_str());
    throw std::runtime_error(path + ": close failed: " + errno_text());
  }
  if (::rename(tmpl.c_str(), target.c_str()) != 0) {
    const std::string why = errno_text();
    ::unlink(tmpl.c_str());
    throw std::runtime_error(path + ": rename failed: " + why);
  }
  // Make the rename itself durable.
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

LoadResult load_calibration(const std::string& path) noexcept {
  LoadResult r;
  try {
    const std::optional<std::string> text = read_file(path);
    if (!text) {
      r.status = LoadStatus::kMissing;
      r.message = path + ": missing";
      return r;
    }
    YAML::Node root;
    try {
      root = YAML::Load(*text);
    } catch (const YAML::Exception& e) {
      throw Corrupt{"line " + std::to_string(e.mark.line + 1) + ": " + e.msg};
    }
    if (!root.IsMap()) throw Corrupt{"not a YAML mapping"};
    if (!root["format"] || root["format"].as<std::string>() != kCalibrationFormat)
      throw Corrupt{std::string("not a ") + kCalibrationFormat + " file"};
    // The version decides how the rest reads, so it is checked before anything else.
    const YAML::Node version = need(root, "version", "");
    int v = 0;
    try {
      v = version.as<int>();
    } catch (const YAML::Exception&) {
      throw Corrupt{"version: not an integer"};
    }
    if (v != kCalibrationVersion) {
      r.status = LoadStatus::kUnsupportedVersion;
      r.message = path + ": version " + std::to_string(v) + " not supported (this build reads " +
                  std::to_string(kCalibrationVersion) + ")";
      return r;
    }
    StoredCalibration value = parse_payload(root);
    const std::string stored = need(root, "checksum", "").as<std::string>();
    const std::string actual = hex32(crc_of(canonical_payload(value)));
    if (stored != actual) throw Corrupt{"checksum mismatch (file says " + stored + ", content gives " + actual + ")"};
    // After the checksum: an intact file whose values no magnetometer can have.
    if (const std::string why = implausibility(value.calibration); !why.empty()) {
      r.status = LoadStatus::kImplausible;
      r.message = path + ": implausible calibration: " + why;
      return r;
    }
    r.status = LoadStatus::kOk;
    r.value = std::move(value);
  } catch (const Corrupt& c) {
    // The reason may quote the file (a checksum, a yaml-cpp message): never raw bytes.
    r.status = LoadStatus::kCorrupt;
    r.message = path + ": corrupt: " + pdrnav::printable(c.why, 200);
  } catch (const std::exception& e) {
    r.status = LoadStatus::kCorrupt;
    r.message = path + ": corrupt: " + pdrnav::printable(e.what(), 200);
  } catch (...) {
    r.status = LoadStatus::kCorrupt;
    r.message = path + ": corrupt: unreadable";
  }
  return r;
}

}  // namespace pdrnav::magnetometer
