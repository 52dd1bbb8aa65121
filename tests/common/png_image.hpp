#pragma once
// A real PNG file made in memory (zlib for the CRCs and the image data), for tests that need
// a binary file a user might pass by mistake.
#include <zlib.h>

#include <cstdint>
#include <string>

namespace pdrnav::testing {

inline std::string png_big_endian(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
}

inline std::string png_chunk(const std::string& type, const std::string& data) {
  const std::string body = type + data;
  const auto crc = static_cast<std::uint32_t>(
      crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size())));
  return png_big_endian(static_cast<std::uint32_t>(data.size())) + body + png_big_endian(crc);
}

// A valid 16x16 8-bit greyscale PNG (a gradient), as an image editor would write it.
inline std::string png_image() {
  std::string raw;
  for (int y = 0; y < 16; ++y) {
    raw += '\0';  // filter type: none
    for (int x = 0; x < 16; ++x) raw += static_cast<char>(16 * x + y);
  }
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string idat(size, '\0');
  compress(reinterpret_cast<Bytef*>(idat.data()), &size, reinterpret_cast<const Bytef*>(raw.data()),
           static_cast<uLong>(raw.size()));
  idat.resize(size);
  const std::string ihdr = png_big_endian(16) + png_big_endian(16) + std::string("\x08\x00\x00\x00\x00", 5);
  return std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", ihdr) + png_chunk("IDAT", idat) +
         png_chunk("IEND", "");
}

}  // namespace pdrnav::testing
