#include "foothold/perception/elevation_image.h"

#include <cmath>
#include <sstream>

#include "foothold/base/error.h"

namespace foothold {

namespace {

void RequireValidOptions(const ElevationImageOptions& o, const std::string& what) {
  std::ostringstream out;
  out.precision(10);
  if (!(o.resolution_m > 0.0) || !std::isfinite(o.resolution_m)) {
    out << "the cell size of " << what << " must be a positive number of metres, got "
        << o.resolution_m;
  } else if (!std::isfinite(o.z_min_m) || !std::isfinite(o.z_max_m) || !(o.z_min_m < o.z_max_m)) {
    out << "the height range of " << what << " must be finite with z_min below z_max, got ["
        << o.z_min_m << ", " << o.z_max_m << "] m";
  } else if (!o.origin.allFinite()) {
    out << "the map origin (" << o.origin.x() << ", " << o.origin.y() << ") for " << what
        << " is not finite";
  } else {
    return;
  }
  throw InputError(out.str());
}

}  // namespace

std::optional<std::string> EmptyValueProblem(std::uint32_t empty_value, int bit_depth) {
  const std::uint32_t max_value = bit_depth == 16 ? 65535u : 255u;
  if (empty_value <= max_value) return std::nullopt;
  return "is above the largest grey value " + std::to_string(max_value) + " of " +
         (bit_depth == 8 ? "an " : "a ") + std::to_string(bit_depth) + "-bit image";
}

ElevationImageResult ElevationMapFromImage(const GrayImage& image,
                                           const ElevationImageOptions& options,
                                           const std::string& what) {
  RequireValidOptions(options, what);
  FOOTHOLD_CHECK(image.values.size() == image.pixel_count() &&
                     image.transparent.size() == image.pixel_count() &&
                     (image.bit_depth == 8 || image.bit_depth == 16),
                 "inconsistent grey image " << image.width << " x " << image.height);
  if (image.pixel_count() == 0) throw InputError(what + " has no pixels");
  if (options.empty_value) {
    if (const auto problem = EmptyValueProblem(*options.empty_value, image.bit_depth)) {
      throw InputError("the empty value " + std::to_string(*options.empty_value) + " for " + what +
                       " " + *problem);
    }
  }
  if (image.pixel_count() > kMaxMapCells) {
    throw InputError(what + " has " + std::to_string(image.width) + " x " +
                     std::to_string(image.height) + " = " + std::to_string(image.pixel_count()) +
                     " pixels, more than the limit of " + std::to_string(kMaxMapCells) +
                     " map cells (" + std::to_string(kMaxMapBytes) +
                     " bytes with the features); crop or downsample the image");
  }
  GridGeometry g;
  g.origin = options.origin;
  g.resolution_m = options.resolution_m;
  g.cols = image.width;
  g.rows = image.height;
  const double z_ref = std::floor(options.z_min_m);
  ElevationImageResult result{ElevationMap(g, z_ref), {}};
  ElevationImageStats& stats = result.stats;
  stats.pixels = image.pixel_count();
  stats.bit_depth = image.bit_depth;
  const double vmax = image.max_value();
  const double span = options.z_max_m - options.z_min_m;
  std::vector<CellMoments>& cells = result.map.mutable_moments();
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * image.width + x;
      if (image.transparent[k] != 0) {
        ++stats.transparent_pixels;
        continue;
      }
      const std::uint16_t v = image.values[k];
      if (options.empty_value && v == *options.empty_value) {
        ++stats.empty_value_pixels;
        continue;
      }
      // One point at the cell centre: local x = y = 0, so only the z sums are non-zero.
      const double z = options.z_min_m + v / vmax * span;
      CellMoments& m = cells[g.Linear({x, image.height - 1 - y})];
      m.count = 1;
      m.sz = z - z_ref;
      m.szz = m.sz * m.sz;
    }
  }
  stats.empty_pixels = stats.transparent_pixels + stats.empty_value_pixels;
  if (stats.empty_pixels == stats.pixels) {
    std::ostringstream out;
    out << what << " has no measured pixel: all " << stats.pixels << " are empty ("
        << stats.transparent_pixels << " transparent, " << stats.empty_value_pixels
        << " with the empty value)";
    throw InputError(out.str());
  }
  return result;
}

}  // namespace foothold
