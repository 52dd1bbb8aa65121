#pragma once
// The browser console's operator actions (POST /api/command, docs/console.md) as the DDS
// Commands it sends; out of the server so the parsing of an untrusted body can be tested and
// fuzzed on its own.
#include <functional>
#include <optional>
#include <string>

#include "pdrnav/live/idl/pdrnav_live.h"

namespace pdrnav::web {

// A walker's last known height (ENU z, m), for a mark that gives none; nullopt if unknown.
using LastHeight = std::function<std::optional<double>(const std::string& walker)>;

// The page's JSON action, one of {walker, context}, {walker, mark: [x, y] or [x, y, z]},
// {walker, heading_deg}, {walker, reset}, as a Command (id and issuer left to the sender);
// throws std::invalid_argument saying what is wrong with it.
live::Command console_command(const std::string& body, const LastHeight& last_z);

}  // namespace pdrnav::web
