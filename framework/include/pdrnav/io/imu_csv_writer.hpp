#pragma once
// Writes canonical IMU CSV (t,gx,gy,gz,ax,ay,az[,mx,my,mz]; s, rad/s, m/s^2, uT, FLU), the
// format every other log is converted to at the edge.
#include <cstdio>
#include <string>

#include "pdrnav/core/imu_sample.hpp"

namespace pdrnav {

class ImuCsvWriter {
 public:
  ImuCsvWriter(const std::string& path, bool with_mag);
  ~ImuCsvWriter();
  ImuCsvWriter(const ImuCsvWriter&) = delete;
  ImuCsvWriter& operator=(const ImuCsvWriter&) = delete;
  void write(const ImuSample& s);
  void close();

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  bool with_mag_;
};

}  // namespace pdrnav
