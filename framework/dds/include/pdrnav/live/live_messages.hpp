#pragma once
// Between the framework's types and the wire types of pdrnav_live.idl: a batch checked before
// a sample of it reaches a core, a track point as a Footfall message.
#include <optional>
#include <string>
#include <vector>

#include "pdrnav/core/imu_sample.hpp"
#include "pdrnav/geo/local_geodetic_frame.hpp"
#include "pdrnav/live/idl/pdrnav_live.h"
#include "pdrnav/track/track_point.hpp"

namespace pdrnav::live {


// The samples of a batch with finite values, in order; the others are dropped and counted
// (`why`: the first). Time order is the core's to judge (duplicates, reversals, a clock that
// jumps: TimestampGuard), as for a file.
struct BatchCheck {
  std::vector<ImuSample> samples;
  std::uint64_t dropped = 0;
  std::string why;
};
BatchCheck check_batch(const ImuBatch& batch);

// "" if the name can be a walker's, else why not.
std::string walker_name_problem(const std::string& name);

struct FootfallContext {
  std::uint64_t step = 0;
  double distance_m = 0.0;
  bool context_automatic = false;
};
Footfall footfall_message(const std::string& walker, const TrackPoint& p, const FootfallContext& c,
                          const std::optional<geo::LocalGeodeticFrame>& frame);

// Samples of a log as batches of `size` (<= kMaxBatch).
ImuBatch make_batch(const std::string& walker, std::uint64_t seq, const std::vector<ImuSample>& samples);

}  // namespace pdrnav::live
