#include "pdrnav/io/track_csv_writer.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

namespace pdrnav {

namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
}  // namespace

const char* TrackCsvWriter::header() {
  return "t,x,y,z,heading_deg,vx,vy,vz,roll_deg,pitch_deg,step_m,sigma_xy_m,sigma_heading_deg,pdr_heading_deg,source,context,rolling_height_m,sensor_heading_deg,mount_yaw_deg";
}

void TrackCsvWriter::write(const TrackPoint& p) {
  std::fprintf(file_.stream(), "%.4f,%.4f,%.4f,%.4f,%.3f,%.4f,%.4f,%.4f,%.3f,%.3f,%.4f,%.4f,%.4f,%.3f,%s,%s,%.4f,%.3f,%.3f", p.t,
               p.position.x(), p.position.y(), p.position.z(), p.heading_rad * kRadToDeg, p.velocity.x(),
               p.velocity.y(), p.velocity.z(), p.roll_rad * kRadToDeg, p.pitch_rad * kRadToDeg, p.step_length_m,
               p.sigma_horizontal_m, p.sigma_heading_rad * kRadToDeg, p.pdr_heading_rad * kRadToDeg, CsvOutputFile::quote(p.source).c_str(),
               CsvOutputFile::quote(p.context).c_str(), p.rolling_height_m, p.sensor_heading_rad * kRadToDeg,
               p.mount_yaw_rad * kRadToDeg);
  if (frame_) {
    const geo::GeodeticPoint g = frame_->to_geodetic(p.position);
    std::fprintf(file_.stream(), ",%.9f,%.9f,%.4f", g.lat_deg, g.lon_deg, g.alt_m);
  }
  std::fputc('\n', file_.stream());
  file_.end_row();
}

std::string TrackCsvWriter::header(bool geodetic) {
  // Last, after every other column: readers find columns by name, and a track without an
  // origin keeps exactly the header it always had.
  return std::string(header()) + (geodetic ? ",lat_deg,lon_deg,alt_m" : "");
}

}  // namespace pdrnav
