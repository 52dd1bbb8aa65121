#pragma once
// Telling a text file from a binary one by its first bytes, so that a PNG, an executable or a
// compressed archive passed as a log gets "not a CSV text file (...)" rather than a header
// error that sends the user looking for a missing column.
#include <string>
#include <string_view>

namespace pdrnav {

// Bytes of a log's content that the check looks at (a fixed amount, so the verdict does not
// depend on how the file is read).
inline constexpr std::size_t kTextCheckBytes = 4096;

// Why `head`, the start of a file's content, is not text: a known binary format ("PNG image",
// "xz-compressed: ..."), the first NUL or control byte (other than tab, CR, LF, VT, FF) with
// its offset, or more than max(4, 1/64 of head) bytes that are not UTF-8 (a few are a text in
// another encoding, e.g. a Latin-1 degree sign in a header: still text). "" for text. whole: head is the entire content (a
// UTF-8 sequence cut at its end is then invalid, not merely cut by the check's window).
std::string why_not_text(std::string_view head, bool whole);

}  // namespace pdrnav
