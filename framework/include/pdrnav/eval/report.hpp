#pragma once
// Text renderings of scores, shared by `pdrnav evaluate` and anything else that reports them:
// an aligned table for people and a single-line JSON object for scripts.
#include <string>

#include "pdrnav/eval/scoring.hpp"

namespace pdrnav::eval {

// Multi-line, ends with a newline.
std::string format_table(const GcpScore& score);
std::string format_table(const LoopScore& score);

// {"mode":"gcp","strides":..,"missed":..,"missed_strides":[..],"footfalls":..,"distance_m":..,
//  "mean_m":..,"max_m":..,"final_m":..,"mean_pct":..,"max_pct":..,"final_pct":..,
//  "mirrored":..,"rotation_deg":..,"anchor_stride":..}
std::string to_json(const GcpScore& score);
// {"mode":"loop","footfalls":..,"distance_m":..,"end_to_start_m":..,"end_to_start_pct":..}
std::string to_json(const LoopScore& score);

}  // namespace pdrnav::eval
