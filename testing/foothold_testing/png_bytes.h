#pragma once
/// @file
/// Builds small PNG files byte by byte (stored, uncompressed deflate blocks), so that tests can
/// make exactly the pixel formats the readers must handle (8 or 16-bit grey, grey + alpha, RGB,
/// RGBA) without an encoder of those formats in the library.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace foothold::testing {

/// PNG colour types (PNG specification, IHDR).
enum PngColorType : std::uint8_t { kPngGray = 0, kPngRgb = 2, kPngGrayAlpha = 4, kPngRgba = 6 };

namespace png_detail {

inline std::uint32_t Crc32(const std::string& bytes) {
  std::uint32_t crc = 0xffffffffu;
  for (const char ch : bytes) {
    crc ^= static_cast<std::uint8_t>(ch);
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xffffffffu;
}

inline void Put32(std::string& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8)
    out.push_back(static_cast<char>((v >> shift) & 0xff));
}

inline void Chunk(std::string& out, const std::string& type, const std::string& data) {
  Put32(out, static_cast<std::uint32_t>(data.size()));
  const std::string typed = type + data;
  out += typed;
  Put32(out, Crc32(typed));
}

}  // namespace png_detail

/// A PNG of `width` x `height` pixels with `bit_depth` 8 or 16 and colour type `type`;
/// `samples` holds width * height * channels values row by row (row 0 the top), each below
/// 2^bit_depth.
inline std::string MakePng(int width, int height, int bit_depth, PngColorType type,
                           const std::vector<std::uint16_t>& samples) {
  const int channels = type == kPngGray ? 1 : type == kPngGrayAlpha ? 2 : type == kPngRgb ? 3 : 4;
  std::string raw;
  std::size_t k = 0;
  for (int y = 0; y < height; ++y) {
    raw.push_back('\0');  // filter: none
    for (int s = 0; s < width * channels; ++s, ++k) {
      const std::uint16_t v = samples.at(k);
      if (bit_depth == 16) raw.push_back(static_cast<char>(v >> 8));
      raw.push_back(static_cast<char>(v & 0xff));
    }
  }
  // zlib stream of stored deflate blocks (at most 65535 bytes each) and the Adler-32 of raw.
  std::string z = "\x78\x01";
  for (std::size_t at = 0; at == 0 || at < raw.size(); at += 65535) {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - at);
    z.push_back(at + n >= raw.size() ? '\x01' : '\x00');
    z.push_back(static_cast<char>(n & 0xff));
    z.push_back(static_cast<char>(n >> 8));
    z.push_back(static_cast<char>(~n & 0xff));
    z.push_back(static_cast<char>((~n >> 8) & 0xff));
    z.append(raw, at, n);
  }
  std::uint32_t a = 1, b = 0;
  for (const char ch : raw) {
    a = (a + static_cast<std::uint8_t>(ch)) % 65521;
    b = (b + a) % 65521;
  }
  png_detail::Put32(z, (b << 16) | a);
  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string header;
  png_detail::Put32(header, static_cast<std::uint32_t>(width));
  png_detail::Put32(header, static_cast<std::uint32_t>(height));
  header.push_back(static_cast<char>(bit_depth));
  header.push_back(static_cast<char>(type));
  header.append(3, '\0');  // deflate, adaptive filtering, no interlace
  png_detail::Chunk(png, "IHDR", header);
  png_detail::Chunk(png, "IDAT", z);
  png_detail::Chunk(png, "IEND", "");
  return png;
}

}  // namespace foothold::testing
