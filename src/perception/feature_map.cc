#include "foothold/perception/feature_map.h"

#include <cmath>
#include <string>

#include "foothold/base/error.h"

namespace foothold {

void FeatureOptions::Validate(const char* what) const {
  for (double r : radii_m) {
    if (!std::isfinite(r) || r < 0.0) {
      throw UsageError(std::string(what) + " must be a finite number of metres >= 0, got " +
                       std::to_string(r));
    }
  }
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
