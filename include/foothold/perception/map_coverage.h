#pragma once
/// @file
/// How densely the points of a map cover the ground they span (docs/MAP_FORMAT.md, "Coverage"):
/// too fine a resolution for a sparse cloud leaves most cells without a point, and the hole
/// filling then invents more heights than the points measured. MeasureCoverage says so and names
/// the finest resolution at which the points measure most of their ground.

#include <cstddef>
#include <optional>
#include <string>

#include "foothold/perception/elevation_map.h"

namespace foothold {

/// Side of the blocks that define the ground a map's points cover [m]: a block with at least one
/// measured cell is covered. 10 cm, the width of the holes the map fills by default
/// (kDefaultFillHolesM): ground between points closer than this is the ground a map can give.
inline constexpr double kCoverageBlockM = 0.10;
/// A map whose measured cells cover less than this share of its points' ground is sparse.
inline constexpr double kSparseCoverageShare = 0.5;
/// The share a suggested resolution must measure.
inline constexpr double kWellMeasuredShare = 0.8;

/// The measured cells of a map at one resolution.
struct CoverageAt {
  double resolution_m{0.0};
  std::size_t measured_cells{0};  ///< Cells with at least one point.
  /// Their area over the covered ground's area (CoverageReport::ground_m2), in [0, 1].
  double measured_share{0.0};
};

/// What MeasureCoverage found.
struct CoverageReport {
  CoverageAt at_map;                      ///< At the map's own resolution.
  double block_m{0.0};                    ///< Side of the ground blocks (see kCoverageBlockM).
  double ground_m2{0.0};                  ///< Area of the blocks holding a measured cell [m^2].
  std::size_t median_points_per_cell{0};  ///< Over the measured cells (lower median).
  /// When the map is sparse: the finest whole multiple of its resolution at which the points
  /// measure at least kWellMeasuredShare of the same ground; nullopt otherwise, or when no
  /// multiple up to the block side does.
  std::optional<CoverageAt> suggested;
  bool sparse() const { return at_map.measured_share < kSparseCoverageShare; }
};

/// The coverage of `map`'s measured layer (filled cells do not count). Cells are grouped into
/// square blocks of k x k cells, k the smallest whole number with k res >= kCoverageBlockM (at
/// least 1); a coarser resolution m res is measured on blocks of m x m cells aligned with the
/// grid's origin, which is exactly the map built at that resolution from the same origin.
/// Precondition: the map has at least one measured cell (checked).
CoverageReport MeasureCoverage(const ElevationMap& map);

/// For a sparse map, one sentence (no trailing period) that says how little of its ground the
/// points measure, how many cells the hole filling gave a height, and the suggested
/// `--resolution`; empty when the map is not sparse.
std::string SparseMapWarning(const CoverageReport& report, const ElevationMap& map);

}  // namespace foothold
