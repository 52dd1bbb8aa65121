#include "pdrnav/io/track_csv_writer.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <numbers>

#include "pdrnav/common/error.hpp"

namespace pdrnav {

namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// Names come from configuration (instance and context names): quote them if they would
// break the row (RFC 4180: double the quotes inside).
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}
}

const char* TrackCsvWriter::header() {
  return "t,x,y,z,heading_deg,vx,vy,vz,roll_deg,pitch_deg,step_m,sigma_xy_m,sigma_heading_deg,pdr_heading_deg,source,context";
}

TrackCsvWriter::TrackCsvWriter(const std::string& path) : path_(path) {
  if (path == "-") {
    file_ = stdout;
  } else {
    file_ = std::fopen(path.c_str(), "w");
    owned_ = true;
    if (!file_) throw InputError(path, 0, std::string("cannot write track: ") + std::strerror(errno));
  }
  std::fprintf(file_, "%s\n", header());
}

TrackCsvWriter::~TrackCsvWriter() {
  try {
    close();
  } catch (...) {
    // Destructors must not throw; close() already reported what it could.
  }
}

void TrackCsvWriter::write(const TrackPoint& p) {
  std::fprintf(file_, "%.4f,%.4f,%.4f,%.4f,%.3f,%.4f,%.4f,%.4f,%.3f,%.3f,%.4f,%.4f,%.4f,%.3f,%s,%s\n", p.t,
               p.position.x(), p.position.y(), p.position.z(), p.heading_rad * kRadToDeg, p.velocity.x(),
               p.velocity.y(), p.velocity.z(), p.roll_rad * kRadToDeg, p.pitch_rad * kRadToDeg, p.step_length_m,
               p.sigma_horizontal_m, p.sigma_heading_rad * kRadToDeg, p.pdr_heading_rad * kRadToDeg, csv_field(p.source).c_str(), csv_field(p.context).c_str());
  // A footfall is about once a second: flushing every few rows costs nothing and keeps a
  // live file readable (tail -f) and complete up to the last stride if the process dies.
  if (++rows_ % 16 == 0) flush();
}

void TrackCsvWriter::flush() {
  if (file_ && std::fflush(file_) != 0) throw InputError(path_, 0, std::string("write failed: ") + std::strerror(errno));
}

void TrackCsvWriter::close() {
  if (!file_) return;
  std::FILE* f = file_;
  file_ = nullptr;
  const bool failed = std::fflush(f) != 0 || (owned_ && std::fclose(f) != 0);
  if (failed) throw InputError(path_, 0, std::string("write failed: ") + std::strerror(errno));
}

}  // namespace pdrnav
