#pragma once
// Writes the track CSV: one row per footfall, header
//   t,x,y,z,heading_deg,vx,vy,vz,roll_deg,pitch_deg,step_m,sigma_xy_m,sigma_heading_deg,pdr_heading_deg,source,context
// x east, y north, z up (m from the start); headings in compass degrees clockwise from north.
// Every row is flushed as it goes out (durable: fsync'ed too), and always on close or
// destruction, so an error later in the input or a killed process never loses what was
// already written.
#include <string>

#include "pdrnav/io/csv_output_file.hpp"

#include "pdrnav/track/track_point.hpp"

namespace pdrnav {

class TrackCsvWriter {
 public:
  // "-": stdout. durable: fsync after every row.
  explicit TrackCsvWriter(const std::string& path, bool durable = false) : file_(path, header(), "track", durable) {}

  void write(const TrackPoint& p);
  void flush() { file_.flush(); }
  void close() { file_.close(); }
  std::size_t rows() const { return file_.rows(); }
  static const char* header();

 private:
  CsvOutputFile file_;
};

}  // namespace pdrnav
