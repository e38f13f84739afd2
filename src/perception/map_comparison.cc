#include "foothold/perception/map_comparison.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/option_check.h"

namespace foothold {
namespace {

constexpr const char* kOwner = "map comparison option";

void Validate(const MapComparisonOptions& o) {
  RequirePositive(o.tolerance_m, kOwner, "tolerance_m");
  if (!o.region) return;
  const Eigen::Vector4d& r = *o.region;
  if (!r.allFinite() || r[0] > r[1] || r[2] > r[3]) {
    std::ostringstream out;
    out << kOwner << " region = " << r[0] << ", " << r[1] << ", " << r[2] << ", " << r[3]
        << " must be finite XMIN, XMAX, YMIN, YMAX with XMIN <= XMAX and YMIN <= YMAX";
    throw UsageError(out.str());
  }
}

// The offset of `map`'s cells from `reference`'s in whole cells; InputError unless the grids
// have the same cell side and origins a whole number of cells apart.
CellIndex LatticeOffset(const GridGeometry& reference, const GridGeometry& map) {
  const double res = reference.resolution_m;
  const Eigen::Vector2d cells = (reference.origin - map.origin) / res;
  const Eigen::Vector2d whole = cells.array().round();
  constexpr double kTolerance = 1e-6;  // of a cell and of the relative cell side
  if (std::abs(map.resolution_m - res) > kTolerance * res ||
      (cells - whole).cwiseAbs().maxCoeff() > kTolerance) {
    std::ostringstream out;
    out << "the maps do not share a grid: the reference has " << res << " m cells from origin ("
        << reference.origin.x() << ", " << reference.origin.y() << "), the other "
        << map.resolution_m << " m cells from (" << map.origin.x() << ", " << map.origin.y()
        << "); build both with the same --resolution and --origin";
    throw InputError(out.str());
  }
  // Grids farther apart than any grid is wide share no cell: the offset is clamped so that the
  // cell indices stay far from overflowing.
  constexpr double kFar = 1 << 30;
  return CellIndex{static_cast<int>(std::clamp(whole.x(), -kFar, kFar)),
                   static_cast<int>(std::clamp(whole.y(), -kFar, kFar))};
}

bool InRegion(const MapComparisonOptions& o, const Eigen::Vector2d& p) {
  if (!o.region) return true;
  const Eigen::Vector4d& r = *o.region;
  return p.x() >= r[0] && p.x() <= r[1] && p.y() >= r[2] && p.y() <= r[3];
}

// Adds the height difference of one shared cell.
void Count(double error, double tolerance, MapComparison* out) {
  ++out->shared_cells;
  if (std::abs(error) <= tolerance) ++out->agreeing_cells;
  out->mean_error_m += error;
  out->rms_error_m += error * error;
  out->max_abs_error_m = std::max(out->max_abs_error_m, std::abs(error));
}

}  // namespace

double MapComparison::coverage() const {
  return reference_cells == 0
             ? 0.0
             : static_cast<double>(shared_cells) / static_cast<double>(reference_cells);
}

double MapComparison::agreement() const {
  return shared_cells == 0
             ? 0.0
             : static_cast<double>(agreeing_cells) / static_cast<double>(shared_cells);
}

MapComparison CompareElevationMaps(const ElevationMap& reference, const ElevationMap& map,
                                   const MapComparisonOptions& options) {
  Validate(options);
  const GridGeometry& g = reference.geometry();
  const CellIndex offset = LatticeOffset(g, map.geometry());
  MapComparison out;
  for (int j = 0; j < g.rows; ++j) {
    for (int i = 0; i < g.cols; ++i) {
      const CellIndex c{i, j};
      const std::optional<double> z_ref = reference.elevation(c);
      if (!z_ref || !InRegion(options, g.CellCenter(c))) continue;
      ++out.reference_cells;
      const CellIndex m{i + offset.i, j + offset.j};
      if (!map.geometry().Contains(m)) continue;
      if (const std::optional<double> z = map.elevation(m)) {
        Count(*z - *z_ref, options.tolerance_m, &out);
      }
    }
  }
  if (out.shared_cells > 0) {
    const auto n = static_cast<double>(out.shared_cells);
    out.mean_error_m /= n;
    out.rms_error_m = std::sqrt(out.rms_error_m / n);
  }
  return out;
}

}  // namespace foothold
