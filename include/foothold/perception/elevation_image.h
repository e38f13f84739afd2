#pragma once
/// @file
/// An elevation map from a greyscale elevation image, as elevation_mapping_cupy and grid_map
/// store them (docs/RASTER.md): grey value v in [0, vmax] is the height
/// z = z_min + v / vmax (z_max - z_min), one image pixel is one map cell.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "foothold/io/gray_image.h"
#include "foothold/perception/elevation_map.h"

namespace foothold {

/// How the grey values of an elevation image become a map.
struct ElevationImageOptions {
  /// Cell side [m]: the ground size of one pixel. An image does not store it, so there is no
  /// default; must be a positive finite number.
  double resolution_m{0.0};
  double z_min_m{0.0};  ///< Height of grey value 0 [m]; finite and below z_max_m.
  double z_max_m{0.0};  ///< Height of grey value vmax (255 or 65535) [m]; finite.
  /// The grey value that marks an empty (unmeasured) cell; 0 by default, as the images of
  /// elevation_mapping_cupy mark them (so z_min itself is not representable); nullopt: every
  /// opaque pixel is a measurement. Fully transparent pixels (alpha 0) are always empty.
  std::optional<std::uint32_t> empty_value{0};
  /// World position of the map's minimum corner (x0, y0) [m]: the outer corner of the image's
  /// bottom-left pixel.
  Eigen::Vector2d origin{0.0, 0.0};
};

/// What the image held.
struct ElevationImageStats {
  std::size_t pixels{0};              ///< width x height.
  std::size_t empty_pixels{0};        ///< Pixels that became empty cells (both reasons below).
  std::size_t empty_value_pixels{0};  ///< Opaque pixels with the empty value.
  std::size_t transparent_pixels{0};  ///< Pixels with alpha 0.
  int bit_depth{8};                   ///< 8 or 16.
};

/// A map made from an image, with what the image held.
struct ElevationImageResult {
  ElevationMap map;
  ElevationImageStats stats;
};

/// Why `empty_value` cannot mark a pixel of an image of `bit_depth` bits, as the end of a sentence
/// that names the value ("is above ..."), or nullopt when it can (it is at most 2^bit_depth - 1).
std::optional<std::string> EmptyValueProblem(std::uint32_t empty_value, int bit_depth);

/// The elevation map of `image`: pixel (x, y) becomes cell (i, j) = (x, height - 1 - y), so image
/// row 0 (the top of the picture) is the largest y and the picture shows the map as seen from
/// above with +x to the right and +y up. A pixel that is transparent or has the empty value is an
/// empty cell; any other becomes one point at the cell's centre at its height (count 1, exact
/// moments), so every feature works on the map as on a map of a cloud. z_ref is floor(z_min).
/// @throws InputError naming `what` when the resolution is not a positive finite number, the
///   height range is not finite or z_min >= z_max, the origin is not finite, the empty value does
///   not fit the image's bit depth (EmptyValueProblem), no pixel is a measurement, the image has
///   no pixels or more than kMaxMapCells (24,403,223), checked before the map is allocated.
ElevationImageResult ElevationMapFromImage(const GrayImage& image,
                                           const ElevationImageOptions& options,
                                           const std::string& what);

}  // namespace foothold
