#pragma once
/// @file
/// A single-channel raster of 8 or 16-bit samples with a transparency flag per pixel: what an
/// elevation image holds (decoded by DecodeGrayPng in foothold/io/png.h, turned into a map
/// by ElevationMapFromImage in foothold/perception/elevation_image.h).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace foothold {

/// Grey samples of an image, row-major, row 0 the top row of the picture.
struct GrayImage {
  int width{0};      ///< Columns [px].
  int height{0};     ///< Rows [px].
  int bit_depth{8};  ///< 8 or 16: every value lies in 0 .. max_value().
  /// width * height samples; pixel (x, y) is values[y * width + x].
  std::vector<std::uint16_t> values;
  /// width * height flags, 1 where the pixel is fully transparent (alpha 0); all 0 for an image
  /// without alpha.
  std::vector<std::uint8_t> transparent;

  /// 255 for 8-bit samples, 65535 for 16-bit ones.
  std::uint32_t max_value() const { return bit_depth == 16 ? 65535u : 255u; }
  /// Number of pixels.
  std::size_t pixel_count() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
};

}  // namespace foothold
