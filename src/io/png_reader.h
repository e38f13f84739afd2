#pragma once
/// @file
/// Private PNG reader behind Image::DecodePng and DecodeGrayPng (png_reader.cc): checks the
/// whole chunk stream (signature, IHDR, lengths, CRCs, chunk order, IEND) and the size limits
/// before anything is decoded, then decodes with libpng and checks every palette index.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace foothold::internal {

/// An image decoded to RGB8 pixels, or empty `rgb` and a reason in `error`.
struct DecodedRgb8 {
  int width{0}, height{0};
  std::vector<std::uint8_t> rgb{};  ///< width * height * 3 bytes, row-major.
  std::string error{};              ///< Why the bytes were refused.
};

/// Decodes PNG bytes to RGB8 (16-bit samples keep their high byte, alpha is dropped); refuses,
/// before decoding, a broken chunk stream and an image with a side above `max_side` [px] or more
/// than `max_pixels` pixels; refuses a palette index beyond the palette.
DecodedRgb8 DecodePngRgb8(std::string_view bytes, int max_side, long long max_pixels);

/// An image decoded at the file's precision: RGBA samples, or empty `rgba` and a reason in
/// `error`.
struct DecodedRgba16 {
  int width{0}, height{0};
  /// 8 for files of 1 to 8 bits per sample (1, 2 and 4-bit grey are scaled to 0..255 and a
  /// palette is expanded), 16 for 16-bit files.
  int bit_depth{8};
  /// width * height * 4 samples R, G, B, A, row-major, each in 0 .. 2^bit_depth - 1; grey is
  /// stored as R = G = B, a file without alpha has A = 2^bit_depth - 1 except where its tRNS
  /// chunk makes a pixel transparent (A = 0).
  std::vector<std::uint16_t> rgba{};
  std::string error{};  ///< Why the bytes were refused.
};

/// Decodes PNG bytes to RGBA at full precision, with the same checks as DecodePngRgb8.
DecodedRgba16 DecodePngRgba16(std::string_view bytes, int max_side, long long max_pixels);

}  // namespace foothold::internal
