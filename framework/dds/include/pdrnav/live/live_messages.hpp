#pragma once
// Between the framework's types and the wire types of pdrnav_live.idl: a batch checked before
// a sample of it reaches a core, a command before a node applies it, a track point as a
// Footfall message.
#include <optional>
#include <string>
#include <string_view>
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

// "" if `text` is UTF-8 without control characters (C0, DEL, C1), else what is wrong ("not
// UTF-8", "a control character"): names and contexts off the wire go into log lines,
// terminals and pages.
std::string text_problem(std::string_view text);

// "" if the name can be a walker's, else why not: 1 to 64 bytes, text_problem's, not "*".
std::string walker_name_problem(const std::string& name);

// The largest |x|, |y|, |z| of a mark (ENU m from the walker's start): a local frame's worth.
constexpr double kMaxMarkM = 1e7;

// "" if a node can apply the command as it came off the wire, else why not: its walker "*"
// or a name, a known kind, a context to set (text_problem's), finite numbers to mark (within
// kMaxMarkM) or head by (one NaN would stay in the walker's track for good). The senders
// (pdrnav command, the browser console) check with it too.
std::string command_problem(const Command& c);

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
