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

// Length of the valid UTF-8 sequence that starts `text` (RFC 3629: no overlongs, no
// surrogates, at most U+10FFFF; ASCII is 1), or 0 when it is not one (or text is empty).
std::size_t utf8_sequence_length(std::string_view text);

}  // namespace pdrnav
