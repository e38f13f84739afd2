#pragma once
/// @file
/// One value per cell of a map's grid: a layer such as the elevation, a PCA normal component or a
/// cost, as `foothold export` writes them (docs/RASTER.md).

#include <string>
#include <vector>

#include "foothold/perception/elevation_map.h"

namespace foothold {

/// A named grid of doubles on the geometry of an elevation map.
struct MapLayer {
  std::string name;     ///< File-name-safe name, e.g. "normal_z_2cm".
  std::string unit;     ///< "m", "deg", "count", "1" (dimensionless) or "cost" (weight units).
  std::string meaning;  ///< One line saying what the value is.
  GridGeometry geometry;
  /// geometry.cell_count() values, cell (i, j) at [j * cols + i]; NaN where undefined.
  std::vector<double> values;
};

}  // namespace foothold
