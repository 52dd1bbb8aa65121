#pragma once
// Writes canonical IMU CSV (t,gx,gy,gz,ax,ay,az[,mx,my,mz]; s, rad/s, m/s^2, uT, FLU), the
// format every other log is converted to at the edge. "-" writes to stdout, kept free of
// anything else the process prints (CsvOutputFile). Rows are not flushed one by one (a
// converter writes hundreds of thousands a second): close() flushes them and reports a
// failed write.
#include <string>

#include "pdrnav/core/imu_sample.hpp"
#include "pdrnav/io/csv_output_file.hpp"

namespace pdrnav {

class ImuCsvWriter {
 public:
  ImuCsvWriter(const std::string& path, bool with_mag);
  void write(const ImuSample& s);
  void close() { file_.close(); }

 private:
  CsvOutputFile file_;
  bool with_mag_;
};

}  // namespace pdrnav
