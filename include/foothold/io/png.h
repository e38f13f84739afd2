#pragma once
/// @file
/// Reading PNG files: grey elevation images at their full precision (DecodeGrayPng) and RGB8
/// pixels (DecodeRgb8Png, behind the figures' Image::DecodePng). Every chunk is checked (lengths,
/// CRCs, order) and the size limits below before a pixel is allocated (docs/RASTER.md).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/io/gray_image.h"

namespace foothold {

/// Widest and tallest PNG read [px].
inline constexpr int kMaxPngSide = 32768;
/// Largest PNG decoded [px]: 2^26 px is 192 MiB of RGB, far above any map figure (a 1 cm map of
/// 50 m x 50 m drawn one pixel a cell is 2.5e7 px); a header claiming more is refused before the
/// pixels are allocated.
inline constexpr long long kMaxPngPixels = 1LL << 26;

/// RGB8 pixels of a decoded PNG, row-major, 3 bytes a pixel.
struct Rgb8Pixels {
  int width{0};                   ///< Columns [px].
  int height{0};                  ///< Rows [px].
  std::vector<std::uint8_t> rgb;  ///< width * height * 3 bytes.
};

/// Decodes PNG bytes (grey, grey-alpha, RGB or RGBA, 8 bit; alpha is dropped; a 16-bit file is
/// reduced to 8 bits). Throws InputError naming `what` when the bytes are not such a PNG or
/// exceed kMaxPngSide a side or kMaxPngPixels pixels. DecodeGrayPng keeps 16 bits.
Rgb8Pixels DecodeRgb8Png(std::string_view bytes, const std::string& what);

/// Decodes a greyscale PNG at its full precision: 8 or 16-bit grey, grey + alpha, and RGB or RGBA
/// whose R = G = B in every pixel (1, 2 and 4-bit grey and a palette of greys are read as 8 bit);
/// a pixel with alpha 0 is marked transparent. The same limits as DecodeRgb8Png (kMaxPngSide a
/// side, kMaxPngPixels pixels) are checked before the pixels are allocated.
/// @throws InputError naming `what` when the bytes are not a PNG that can be read, or naming the
///   first pixel (x, y) whose R, G and B differ, with its values.
GrayImage DecodeGrayPng(std::string_view bytes, const std::string& what);

/// Reads and decodes the PNG file `path` with DecodeGrayPng; throws InputError naming `path` when
/// it cannot be read or is not a grey PNG.
GrayImage LoadGrayPng(const std::string& path);

}  // namespace foothold
