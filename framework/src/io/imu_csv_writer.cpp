#include "pdrnav/io/imu_csv_writer.hpp"

#include <cstdio>

namespace pdrnav {

ImuCsvWriter::ImuCsvWriter(const std::string& path, bool with_mag)
    : file_(path, with_mag ? "t,gx,gy,gz,ax,ay,az,mx,my,mz" : "t,gx,gy,gz,ax,ay,az", "canonical IMU CSV"),
      with_mag_(with_mag) {}

void ImuCsvWriter::write(const ImuSample& s) {
  std::FILE* f = file_.stream();
  // 9 significant digits keep float-grade sensor data exact without bloating the file.
  std::fprintf(f, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", s.t, s.gyro.x(), s.gyro.y(), s.gyro.z(), s.accel.x(),
               s.accel.y(), s.accel.z());
  if (with_mag_) std::fprintf(f, ",%.9g,%.9g,%.9g", s.mag.x(), s.mag.y(), s.mag.z());
  std::fputc('\n', f);
}

}  // namespace pdrnav
