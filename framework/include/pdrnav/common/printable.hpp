#pragma once
// Quoting file content in a one-line message: a corrupt file must not put control bytes
// (terminal escapes, NULs, newlines) or invalid UTF-8 on the user's terminal or in a log.
#include <cstddef>
#include <string>
#include <string_view>

namespace pdrnav {

// `text` with control bytes, DEL, backslash and bytes that are not part of valid UTF-8
// written as \xNN (valid UTF-8 sequences pass through), cut after `max_bytes` input bytes
// with "..." appended. Not quoted: the caller adds quotes if it wants them.
std::string printable(std::string_view text, std::size_t max_bytes = 40);

}  // namespace pdrnav
