#pragma once
// Writes the track CSV: one row per footfall, header
//   t,x,y,z,heading_deg,vx,vy,vz,roll_deg,pitch_deg,step_m,sigma_xy_m,sigma_heading_deg,pdr_heading_deg,source,context
// x east, y north, z up (m from the start); headings in compass degrees clockwise from north.
// Every row is flushed as it goes out (durable: fsync'ed too), and always on close or
// destruction, so an error later in the input or a killed process never loses what was
// already written.
#include <optional>
#include <string>
#include <utility>

#include "pdrnav/geo/local_geodetic_frame.hpp"
#include "pdrnav/io/csv_output_file.hpp"

#include "pdrnav/track/track_point.hpp"

namespace pdrnav {

class TrackCsvWriter {
 public:
  // "-": stdout. durable: fsync after every row. With a geodetic frame (the start's place on
  // the Earth) every row ends with lat_deg,lon_deg,alt_m (WGS84; 9 decimals ~ 0.1 mm).
  explicit TrackCsvWriter(const std::string& path, bool durable = false,
                          std::optional<geo::LocalGeodeticFrame> frame = std::nullopt)
      : frame_(std::move(frame)), file_(path, header(frame_.has_value()).c_str(), "track", durable) {}

  void write(const TrackPoint& p);
  void flush() { file_.flush(); }
  void close() { file_.close(); }
  std::size_t rows() const { return file_.rows(); }
  static const char* header();
  // header(), plus the geodetic columns when `geodetic`.
  static std::string header(bool geodetic);

 private:
  std::optional<geo::LocalGeodeticFrame> frame_;
  CsvOutputFile file_;
};

}  // namespace pdrnav
