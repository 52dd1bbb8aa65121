#include "pdrnav/io/text_content.hpp"

#include <algorithm>
#include <cstdio>
#include <string>

#include "pdrnav/common/printable.hpp"

namespace pdrnav {

namespace {

struct Magic {
  std::string_view bytes;
  const char* what;
};

// Formats a log is mistaken for most often; each starts with bytes no CSV starts with.
constexpr Magic kMagics[] = {
    {"\x89PNG\r\n\x1a\n", "PNG image"},
    {"\xFF\xD8\xFF", "JPEG image"},
    {"\x7F" "ELF", "ELF executable or library"},
    {"PK\x03\x04", "ZIP archive; a spreadsheet (.xlsx, .ods) is one: export it as CSV"},
    {"\xD0\xCF\x11\xE0\xA1\xB1\x1A\xE1", "OLE document; an .xls workbook is one: export it as CSV"},
    {"%PDF-", "PDF document"},
    {"\xFD" "7zXZ", "xz-compressed: only gzip is read, unpack it with xz -d"},
    {"BZh", "bzip2-compressed: only gzip is read, unpack it with bzip2 -d"},
    {"\x28\xB5\x2F\xFD", "zstd-compressed: only gzip is read, unpack it with zstd -d"},
    {"\xFF\xFE", "UTF-16 text: convert it to UTF-8"},
    {"\xFE\xFF", "UTF-16 text: convert it to UTF-8"},
};

std::string at(const char* what, unsigned char byte, std::size_t offset) {
  char buf[96];
  if (byte == 0) std::snprintf(buf, sizeof buf, "%s at offset %zu", what, offset);
  else std::snprintf(buf, sizeof buf, "%s 0x%02x at offset %zu", what, byte, offset);
  return buf;
}

}  // namespace

std::string why_not_text(std::string_view head, bool whole) {
  for (const Magic& m : kMagics)
    if (head.starts_with(m.bytes)) return m.what;
  // A few bytes that are not UTF-8 are a text in another encoding (a Latin-1 degree sign in a
  // header), which the columns may well not need; only many of them make binary data.
  const std::size_t max_foreign = std::max<std::size_t>(4, head.size() / 64);
  std::size_t foreign = 0;
  std::string first_foreign;
  for (std::size_t i = 0; i < head.size();) {
    const unsigned char c = static_cast<unsigned char>(head[i]);
    if (c == 0) return at("NUL byte", c, i);
    if (c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\v' && c != '\f') return at("control byte", c, i);
    if (c < 0x80) {
      ++i;
      continue;
    }
    const std::size_t n = utf8_sequence_length(head.substr(i));
    // A sequence the window cut short is not evidence (at most 3 bytes of a 4-byte one).
    if (n == 0 && !whole && head.size() - i < 4) break;
    if (n == 0) {
      if (first_foreign.empty()) first_foreign = at("byte", c, i);
      if (++foreign > max_foreign)
        return first_foreign + " and " + std::to_string(foreign - 1) + " more are not UTF-8 (binary data, or text in " +
               "another encoding: convert it to UTF-8)";
      ++i;
      continue;
    }
    i += n;
  }
  return {};
}

}  // namespace pdrnav
