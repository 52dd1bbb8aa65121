#include "pdrnav/io/track_csv_writer.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

namespace pdrnav {

namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
}  // namespace

const char* TrackCsvWriter::header() {
  return "t,x,y,z,heading_deg,vx,vy,vz,roll_deg,pitch_deg,step_m,sigma_xy_m,sigma_heading_deg,pdr_heading_deg,source,context,rolling_height_m";
}

void TrackCsvWriter::write(const TrackPoint& p) {
  std::fprintf(file_.stream(), "%.4f,%.4f,%.4f,%.4f,%.3f,%.4f,%.4f,%.4f,%.3f,%.3f,%.4f,%.4f,%.4f,%.3f,%s,%s,%.4f\n", p.t,
               p.position.x(), p.position.y(), p.position.z(), p.heading_rad * kRadToDeg, p.velocity.x(),
               p.velocity.y(), p.velocity.z(), p.roll_rad * kRadToDeg, p.pitch_rad * kRadToDeg, p.step_length_m,
               p.sigma_horizontal_m, p.sigma_heading_rad * kRadToDeg, p.pdr_heading_rad * kRadToDeg, CsvOutputFile::quote(p.source).c_str(),
               CsvOutputFile::quote(p.context).c_str(), p.rolling_height_m);
  file_.end_row();
}

}  // namespace pdrnav
