#include "pdrnav/magnetometer/calibration_store.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <yaml-cpp/yaml.h>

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

StoredCalibration parse_payload(const YAML::Node& root) {
  StoredCalibration v;
  MagnetometerCalibration& c = v.calibration;
  const YAML::Node made = need(root, "made", "");
  v.origin.data_t_start_s = field(made, "data_t_start_s", "made.");
  v.origin.data_t_end_s = field(made, "data_t_end_s", "made.");
  v.origin.source = need(made, "source", "made.").as<std::string>();
  v.origin.levelled_input = need(made, "levelled_input", "made.").as<bool>();
  if (const YAML::Node site = made["site"]) {
    v.origin.site = CalibrationSite{field(site, "latitude_deg", "made.site."), field(site, "longitude_deg", "made.site."),
                                    field(site, "altitude_m", "made.site.")};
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
  const double points = field(st, "points", "stats.");
  if (points < 0 || points != std::floor(points)) throw Corrupt{"stats.points: not a count"};
  s.points = static_cast<std::size_t>(points);
  // Written since the full-rate background calibration; older files: one point per footfall.
  if (st["footfalls"]) {
    const double f = field(st, "footfalls", "stats.");
    if (f < 0 || f != std::floor(f)) throw Corrupt{"stats.footfalls: not a count"};
    s.footfalls = static_cast<std::size_t>(f);
  }
  s.plane_rms_uT = field(st, "plane_rms_uT", "stats.");
  s.ellipse_rms_uT = field(st, "ellipse_rms_uT", "stats.");
  s.plane_sigma_uT = field(st, "plane_sigma_uT", "stats.");
  s.ellipse_sigma_uT = field(st, "ellipse_sigma_uT", "stats.");
  s.outlier_fraction = field(st, "outlier_fraction", "stats.");
  s.misalignment_rad = field(st, "misalignment_rad", "stats.");
  s.axis_ratio = field(st, "axis_ratio", "stats.");
  s.max_azimuth_gap_rad = field(st, "max_azimuth_gap_rad", "stats.");
  s.in_plane_ratio = field(st, "in_plane_ratio", "stats.");
  s.solver_iterations = static_cast<int>(field(st, "solver_iterations", "stats."));
  s.converged = need(st, "converged", "stats.").as<bool>();
  return v;
}

}  // namespace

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
    o << "  site: {latitude_deg: " << num(v.origin.site->latitude_deg) << ", longitude_deg: "
      << num(v.origin.site->longitude_deg) << ", altitude_m: " << num(v.origin.site->altitude_m) << "}\n";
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
  const fs::path target(path);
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
  if (::rename(tmpl.c_str(), path.c_str()) != 0) {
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
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      r.status = LoadStatus::kMissing;
      r.message = path + ": missing";
      return r;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Corrupt{"cannot be read"};
    std::stringstream buf;
    buf << in.rdbuf();
    YAML::Node root;
    try {
      root = YAML::Load(buf.str());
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
    r.status = LoadStatus::kOk;
    r.value = std::move(value);
  } catch (const Corrupt& c) {
    r.status = LoadStatus::kCorrupt;
    r.message = path + ": corrupt: " + c.why;
  } catch (const std::exception& e) {
    r.status = LoadStatus::kCorrupt;
    r.message = path + ": corrupt: " + e.what();
  } catch (...) {
    r.status = LoadStatus::kCorrupt;
    r.message = path + ": corrupt: unreadable";
  }
  return r;
}

}  // namespace pdrnav::magnetometer
