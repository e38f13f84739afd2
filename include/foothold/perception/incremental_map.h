#pragma once
/// @file
/// Per-frame mapping: an elevation map and its features kept up to date as camera frames arrive.
/// Adding a frame updates the moments of the cells its points fall into; UpdateFeatures then
/// recomputes the PCA (both radii) of exactly the cells whose disk (cell_disk.h, the larger of
/// the two radii) holds such a cell, and no other: the PCA of a cell reads only the moments of
/// the cells of its disks, so no other result can have changed. The recomputation runs the
/// engine of ComputeFeatureMapFast (disk_pca_rows.h) over row spans, which gives each cell the
/// same arithmetic whatever span it sits in: after any sequence of AddPoints and UpdateFeatures,
/// features() equals ComputeFeatureMapFast(map(), options) bit for bit. docs/PERFORMANCE.md,
/// "Per-frame mapping".

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "foothold/perception/disk_pca_rows.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/perception/pca.h"

namespace foothold {

/// What IncrementalMap::AddPoints did with the points it was given; every point is in exactly
/// one of added, non_finite and off_grid.
struct AddPointsStats {
  std::size_t points_in{0};  ///< Points given.
  std::size_t added{0};      ///< Points that went into a cell.
  /// Not added: a coordinate is NaN, infinite or beyond kMaxPointCoordinateM (the limit the
  /// readers and BuildElevationMap enforce).
  std::size_t non_finite{0};
  std::size_t off_grid{0};  ///< Not added: x, y outside the grid.

  AddPointsStats& operator+=(const AddPointsStats& o);
};

/// An ElevationMap and its FeatureMap, updated frame by frame. The grid is fixed at
/// construction: points outside it are counted (AddPointsStats::off_grid), never added.
///
/// Filled layer (hole filling, docs/MAP_FORMAT.md): the features never read it (the PCA sees
/// measured moments only, as in ComputeFeatureMapFast), so it changes no result here. A cell that
/// gets a point loses its filled height (ElevationMap::AddPoint); the other filled heights stay
/// as they were and new holes are not filled: run FillHoles on a copy of map() to refresh them.
class IncrementalMap {
 public:
  /// Takes `map` as it is (possibly holding earlier frames) and computes all its features once,
  /// ComputeFeatureMapFast(map, options, threads). Throws InputError for a bad radius.
  explicit IncrementalMap(ElevationMap map, const FeatureOptions& options = {}, int threads = 0);

  const ElevationMap& map() const { return map_; }
  /// The features as of the last UpdateFeatures (or the construction).
  const FeatureMap& features() const { return features_; }
  /// Cells that got points since the last UpdateFeatures.
  std::size_t pending_cells() const { return pending_; }
  /// AddPointsStats summed over every AddPoints call since construction.
  const AddPointsStats& totals() const { return totals_; }

  /// Adds world-frame points to the map's moments, in order (the sums a cell gets are those
  /// BuildElevationMap would give the same points on the same grid and z_ref), and records the
  /// cells they fall into. Non-finite and off-grid points are counted and skipped. An empty
  /// batch changes nothing.
  AddPointsStats AddPoints(std::span<const Eigen::Vector3d> points_W);

  /// Recomputes both radii of every cell whose larger-radius disk holds a cell that got points
  /// since the last call, and returns how many cells that is (0 when no point was added).
  std::size_t UpdateFeatures();

 private:
  // A run of consecutive cells [lo, hi) of row j, the rank-th run of its row.
  struct Run {
    int j, lo, hi, rank;
  };
  void MarkTouched(std::size_t cell, int i, int j);
  void DilateTouchedRows();
  void DilateRow(int j);
  void MarkDirty(int j, int x0, int x1);
  void CollectDirtyRuns();
  std::size_t RecomputeRank(int rank);
  void ClearMarks();

  ElevationMap map_;
  FeatureMap features_;
  internal::DiskPcaRows engine_;
  std::vector<int> reach_width_;  // half-width of the union of the disks in row dj + reach
  AddPointsStats totals_;
  std::size_t pending_{0};
  // Per cell: 1 when it got points (touched_) / its features must be recomputed (dirty_).
  std::vector<std::uint8_t> touched_, dirty_;
  // Per row, the column hull [lo, hi) of its touched (dirty) cells; empty when lo >= hi.
  std::vector<int> touched_lo_, touched_hi_, dirty_lo_, dirty_hi_;
  int touched_j0_{0}, touched_j1_{0};         // rows [j0, j1) hold touched cells
  int dirty_j0_{0}, dirty_j1_{0};             // rows [j0, j1) hold dirty cells
  std::vector<std::pair<int, int>> widened_;  // DilateRow: the run [lo, hi) being widened, per row
  std::vector<Run> runs_;
  int max_rank_{0};
  std::vector<int> span_lo_, span_hi_;
  std::vector<PcaResult> scratch_;
};

}  // namespace foothold
