#include "foothold/perception/feature_map.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "foothold/base/error.h"
#include "foothold/base/format.h"
#include "foothold/perception/cell_disk.h"

namespace foothold {

void FeatureOptions::Validate(const char* what) const {
  for (double r : radii_m) {
    if (!std::isfinite(r) || r < 0.0) {
      throw UsageError(std::string(what) + " must be a finite number of metres >= 0, got " +
                       std::to_string(r));
    }
  }
}

bool RadiusTooSmallForCells(double radius_m, double resolution_m) {
  return CellDisk(radius_m, resolution_m).size() < kPcaMinPoints;
}

FeatureOptions RadiiForCells(double resolution_m) {
  FeatureOptions options;
  options.radii_m = {resolution_m, 2.5 * resolution_m};
  return options;
}

std::string RadiiText(const FeatureOptions& options) {
  return FormatSignificant(options.radii_m[0], 6) + "," + FormatSignificant(options.radii_m[1], 6);
}

std::string CoarseMapRadiiWarning(const FeatureOptions& options, double resolution_m) {
  const double r = std::min(options.radii_m[0], options.radii_m[1]);
  if (!RadiusTooSmallForCells(r, resolution_m)) return {};
  return "the " + FormatSignificant(100.0 * r, 6) + " cm PCA radius reaches no neighbour of a " +
         FormatSignificant(100.0 * resolution_m, 6) + " cm cell, so the PCA (it needs " +
         std::to_string(kPcaMinPoints) +
         " points) sees one cell's points: on a map with one point per cell every feature at "
         "that radius is invalid; give --radii suited to the map, e.g. --radii " +
         RadiiText(RadiiForCells(resolution_m)) + " (1 and 2.5 cells)";
}

FeatureMap::FeatureMap(const GridGeometry& geometry, const FeatureOptions& options)
    : geometry_(geometry),
      options_(options),
      results_(geometry.cell_count() * kFeatureRadiusCount) {}

const PcaResult& FeatureMap::at(CellIndex c, int k) const {
  FOOTHOLD_CHECK(geometry_.Contains(c) && k >= 0 && k < kFeatureRadiusCount,
                 "cell (" << c.i << "," << c.j << ") radius index " << k << " outside "
                          << geometry_.cols << "x" << geometry_.rows);
  return at_linear(geometry_.Linear(c), k);
}

PcaResult& FeatureMap::mutable_at(CellIndex c, int k) {
  FOOTHOLD_CHECK(geometry_.Contains(c) && k >= 0 && k < kFeatureRadiusCount,
                 "cell (" << c.i << "," << c.j << ") radius index " << k << " outside "
                          << geometry_.cols << "x" << geometry_.rows);
  return mutable_at_linear(geometry_.Linear(c), k);
}

std::size_t FeatureMap::valid_count(int k) const {
  FOOTHOLD_CHECK(k >= 0 && k < kFeatureRadiusCount, "radius index " << k);
  std::size_t n = 0;
  for (std::size_t c = 0; c < geometry_.cell_count(); ++c) n += at_linear(c, k).valid;
  return n;
}

}  // namespace foothold
