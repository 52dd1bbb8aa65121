#include "pdrnav/io/imu_csv_writer.hpp"

#include <cerrno>
#include <cstring>

#include "pdrnav/common/error.hpp"

namespace pdrnav {

ImuCsvWriter::ImuCsvWriter(const std::string& path, bool with_mag) : path_(path), with_mag_(with_mag) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw InputError(path, 0, std::string("cannot write: ") + std::strerror(errno));
  std::fputs(with_mag ? "t,gx,gy,gz,ax,ay,az,mx,my,mz\n" : "t,gx,gy,gz,ax,ay,az\n", file_);
}

ImuCsvWriter::~ImuCsvWriter() {
  if (file_) std::fclose(file_);
}

void ImuCsvWriter::write(const ImuSample& s) {
  // 9 significant digits keep float-grade sensor data exact without bloating the file.
  std::fprintf(file_, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", s.t, s.gyro.x(), s.gyro.y(), s.gyro.z(), s.accel.x(),
               s.accel.y(), s.accel.z());
  if (with_mag_) std::fprintf(file_, ",%.9g,%.9g,%.9g", s.mag.x(), s.mag.y(), s.mag.z());
  std::fputc('\n', file_);
}

void ImuCsvWriter::close() {
  if (!file_) return;
  std::FILE* f = file_;
  file_ = nullptr;
  if (std::fclose(f) != 0) throw InputError(path_, 0, std::string("write failed: ") + std::strerror(errno));
}

}  // namespace pdrnav
