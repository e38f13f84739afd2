#pragma once
/// @file
/// Normal and curvature (Section 3.2, Eq. 12-18) of every cell of an elevation map for the two
/// radii of Section 4.2, computed two ways that give the same answer:
///  - the reference follows Fig. 5 and Eq. 13-18 literally: gather the cells of the disk, all
///    their points, build A, A^T A and eigen-decompose it with Eigen's iterative solver;
///  - the fast path never touches a point: it combines the per-cell moments of the map over the
///    disk (row spans, exact parallel-axis shifts in local frames), then solves the 3x3 problem
///    in closed form, on several threads.
/// Definitions, the validity rule and the numerics: docs/FEATURES.md.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "foothold/base/geometry.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/pca.h"
#include "foothold/perception/point_buckets.h"

namespace foothold {

/// Number of PCA radii in a FeatureMap (Section 4.2: 2 cm and 5 cm).
inline constexpr int kFeatureRadiusCount = 2;

/// Options of the feature computation.
struct FeatureOptions {
  /// Search radii r_normal [m]; index 0 feeds lambda_1..4 and index 1 lambda_5..8 of Eq. 20.
  std::array<double, kFeatureRadiusCount> radii_m{0.02, 0.05};  // Section 4.2: "2 cm and 5 cm"

  /// Throws InputError naming `what` when a radius is not a finite number >= 0.
  void Validate(const char* what = "feature radius") const;
};

/// Whether the disk of `radius_m` (CellDisk: the cells whose centres lie within it) on cells of
/// `resolution_m` holds fewer cells than the PCA needs points (kPcaMinPoints): a radius under one
/// cell reaches no neighbour, so on a map with one point per cell (an image) every feature at
/// that radius is invalid for too few points (docs/FEATURES.md, "Minimum data, stated").
bool RadiusTooSmallForCells(double radius_m, double resolution_m);

/// Radii suited to cells of `resolution_m`: one cell and 2.5 cells (docs/REAL_DATA.md, `@R1,R2`).
FeatureOptions RadiiForCells(double resolution_m);

/// `options`' radii for the command line, "R1,R2" in metres (e.g. "0.04,0.1").
std::string RadiiText(const FeatureOptions& options);

/// One sentence for a map of cells `resolution_m` wide when a radius of `options` is too small
/// for them (RadiusTooSmallForCells): it names the radius, the cell, --radii and the radii of
/// RadiiForCells; empty when every radius reaches enough cells.
std::string CoarseMapRadiiWarning(const FeatureOptions& options, double resolution_m);

/// Per cell and per radius index the PcaResult, on the grid of the map it was computed from.
class FeatureMap {
 public:
  FeatureMap() = default;
  /// All cells invalid (kTooFewPoints, 0 points) on `geometry`.
  FeatureMap(const GridGeometry& geometry, const FeatureOptions& options);

  const GridGeometry& geometry() const { return geometry_; }
  const FeatureOptions& options() const { return options_; }
  /// Radius of radius index k [m].
  double radius_m(int k) const { return options_.radii_m[static_cast<std::size_t>(k)]; }

  /// Result of cell c at radius index k (0 or 1); preconditions checked.
  const PcaResult& at(CellIndex c, int k) const;
  PcaResult& mutable_at(CellIndex c, int k);
  /// Unchecked access by linear cell index (GridGeometry::Linear) for hot loops.
  const PcaResult& at_linear(std::size_t cell, int k) const {
    return results_[cell * kFeatureRadiusCount + static_cast<std::size_t>(k)];
  }
  PcaResult& mutable_at_linear(std::size_t cell, int k) {
    return results_[cell * kFeatureRadiusCount + static_cast<std::size_t>(k)];
  }
  /// Number of cells whose result at radius index k is valid.
  std::size_t valid_count(int k) const;

 private:
  GridGeometry geometry_;
  FeatureOptions options_;
  std::vector<PcaResult> results_;  // cell-major: [cell * kFeatureRadiusCount + k]
};

/// Fast PCA of every cell for both radii from the map's moments (no points needed).
/// `threads` = 0 uses std::thread::hardware_concurrency(). Throws InputError for a bad radius.
FeatureMap ComputeFeatureMapFast(const ElevationMap& map, const FeatureOptions& options = {},
                                 int threads = 0);

/// Reference PCA of every cell for both radii (Fig. 5, Eq. 13-18) from the points.
/// Precondition: `buckets` holds the cloud `map` was built from (PointBuckets::Matches, checked).
/// Throws InputError for a bad radius.
FeatureMap ComputeFeatureMapReference(const ElevationMap& map, const PointBuckets& buckets,
                                      const FeatureOptions& options = {});

/// Fast PCA of one cell for radius `radius_m` [m] from the map's moments, on demand (for example
/// for the few cells a selection looks at). Precondition: map.geometry().Contains(cell) (checked).
PcaResult ComputeCellPcaFast(const ElevationMap& map, CellIndex cell, double radius_m);

/// Reference PCA of one cell for radius `radius_m` [m] (Fig. 5, Eq. 13-18) from the points.
PcaResult ComputeCellPcaReference(const ElevationMap& map, const PointBuckets& buckets,
                                  CellIndex cell, double radius_m);

}  // namespace foothold
