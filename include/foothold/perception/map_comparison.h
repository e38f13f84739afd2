#pragma once
/// @file
/// Two elevation maps of the same place compared cell by cell: how many of the reference's
/// measured cells the other map has, and how far their heights lie apart (docs/LOCALISATION.md,
/// "Many frames at once", compares the map of registered frames with the map of the true poses).

#include <Eigen/Core>
#include <cstddef>
#include <optional>

#include "foothold/perception/elevation_map.h"

namespace foothold {

/// What CompareElevationMaps counts.
struct MapComparisonOptions {
  /// A shared cell agrees when its heights differ by at most this [m]. Must be finite and > 0.
  double tolerance_m{0.02};
  /// Only the reference's cells whose centre lies in [xmin, xmax] x [ymin, ymax] [m] count; all
  /// when nullopt. Must not be empty (xmin <= xmax, ymin <= ymax) and finite.
  std::optional<Eigen::Vector4d> region;
};

/// The measured layers compared (filled cells, docs/MAP_FORMAT.md, count as unknown).
struct MapComparison {
  std::size_t reference_cells{0};  ///< Measured cells of the reference (in the region).
  std::size_t shared_cells{0};     ///< Of those, the cells the map has measured too.
  std::size_t agreeing_cells{0};   ///< Shared cells whose heights differ by <= tolerance_m.
  double mean_error_m{0.0};        ///< Mean of map - reference over the shared cells [m].
  double rms_error_m{0.0};         ///< RMS of map - reference over the shared cells [m].
  double max_abs_error_m{0.0};     ///< Largest |map - reference| [m].

  /// Fraction of the reference's cells the map has (0 when the reference has none).
  double coverage() const;
  /// Fraction of the shared cells that agree (0 when none is shared).
  double agreement() const;
};

/// Compares `map` with `reference` cell by cell. The two grids must have the same cell side and
/// origins a whole number of cells apart (e.g. both built with the same --resolution and
/// --origin); a cell of the reference is matched with the map's cell at the same place. Throws
/// UsageError for bad options and InputError naming both grids when they do not share a lattice.
MapComparison CompareElevationMaps(const ElevationMap& reference, const ElevationMap& map,
                                   const MapComparisonOptions& options = {});

}  // namespace foothold
