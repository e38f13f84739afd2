#pragma once
/// @file
/// The feature vector xi (Eq. 20) of many cells at once, for a foothold selection's candidate
/// region (Section 6.1): the PCA runs on the row-span engine of ComputeFeatureMapFast
/// (disk_pca_rows.h) over just the column spans the cells occupy in each row, and the terrain and
/// position features are evaluated in one pass with the map's elevations and the circle offsets
/// looked up once. The values are those of ComputeFeatureVector(map, cell, ...) with the PCA on
/// demand, to rounding (the moments are summed in another order; tested with the fast-vs-reference
/// tolerances of docs/FEATURES.md). "Region evaluation" in docs/FEATURES.md has the details.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "foothold/base/geometry.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/perception/pca.h"
#include "foothold/planning/feature_vector.h"

namespace foothold {

namespace internal {
class DiskPcaRows;
}  // namespace internal

/// Evaluates xi for a set of cells; a reusable workspace (a loop over steps or legs allocates only
/// while its regions grow). Not thread-safe: one evaluator per thread.
class RegionFeatureEvaluator {
 public:
  /// The PCA radii of `options`; throws InputError for a bad radius (FeatureOptions::Validate).
  explicit RegionFeatureEvaluator(const FeatureOptions& options = {});
  ~RegionFeatureEvaluator();
  RegionFeatureEvaluator(RegionFeatureEvaluator&&) noexcept;
  RegionFeatureEvaluator& operator=(RegionFeatureEvaluator&&) noexcept;

  const FeatureOptions& options() const { return options_; }

  /// xi of each of `cells` (any order, repeats allowed) for the default foothold `p_W_default`
  /// [m] and the walking direction `heading_rad` (from +x, counter-clockwise): (*xi)[n] is the
  /// vector of cells[n], or nullopt when any of its 11 features is invalid (docs/FEATURES.md),
  /// as ComputeFeatureVector(map, cells[n], p_W_default, heading_rad, options()) decides.
  /// Precondition: every cell on the map (checked).
  void Evaluate(const ElevationMap& map, const std::vector<CellIndex>& cells,
                const Eigen::Vector2d& p_W_default, double heading_rad,
                std::vector<std::optional<FeatureVector>>* xi);

  /// The PCA result of cells[n] of the last Evaluate at radius index k (0 or 1); checked.
  const PcaResult& pca(std::size_t n, int k) const;

 private:
  // The steps of Evaluate, in order, and their parts (region_features.cc).
  struct CircleOffsets;
  struct ElevationTable;
  struct RowSpan;
  void FindRowSpans(const GridGeometry& g, const std::vector<CellIndex>& cells);
  std::size_t NumberSpanCells();
  void ComputeSpanPca(const ElevationMap& map);
  CircleOffsets FindCircleOffsets(const GridGeometry& g) const;
  ElevationTable FillElevationTable(const ElevationMap& map, int margin);
  void ResizeAngleArrays(std::size_t max_span);
  RowSpan RowSpanOf(const ElevationTable& table, int t) const;
  void ComputeRowAngleArguments(const ElevationMap& map, const CircleOffsets& circle,
                                const ElevationTable& table, const RowSpan& s, double cos_h,
                                double sin_h);
  void LoadNormals(const RowSpan& s, int k, double cos_h, double sin_h);
  void MultiplyCirclePoints(const CircleOffsets& circle, const ElevationTable& table,
                            const RowSpan& s, int k);
  void ConcavityArguments(const ElevationMap& map, const CircleOffsets& circle,
                          const ElevationTable& table, const RowSpan& s, int k);
  std::optional<double> ConcavityLiteral(const ElevationMap& map, const ElevationTable& table,
                                         const CircleOffsets& circle, int k, CellIndex c, double cx,
                                         double cy, double z_c, const Eigen::Vector3d& n) const;
  double ElevationAt(const ElevationMap& map, const ElevationTable& table, CellIndex c) const;
  void EvaluateAngles();
  void AssembleVectors(const std::vector<CellIndex>& cells, const ElevationTable& table,
                       const Eigen::Vector2d& p_W_default, double cos_h, double sin_h,
                       std::vector<std::optional<FeatureVector>>* xi) const;

  FeatureOptions options_;
  std::unique_ptr<internal::DiskPcaRows> engine_;  // for the resolution of the last map
  std::vector<CellIndex> cells_;                   // of the last Evaluate
  int j0_{0}, i0_{0}, width_{0};                   // its bounding box: rows from j0_, columns
                                                   // [i0_, i0_ + width_)
  std::vector<int> lo_, hi_;                       // per row: span of columns
  std::vector<std::size_t> row_start_;             // cells of the spans, flat: start of each row
  std::vector<PcaResult> pca_;                     // [flat cell][radius index]
  std::vector<double> z_, x_center_, y_center_;    // elevations and centres around the box
  std::vector<unsigned char> complete_;            // per span cell: all 11 features valid
  std::vector<double> angle_y_, angle_x_, angle_;  // atan2 arguments and results [angle][cell]
  std::vector<double> concavity_deg_;              // f3 where not a batched angle, else NaN
  std::vector<double> nx_, ny_, nz_, nn_, zc_, re_, im_, bad_, zsum_;  // one span, per cell
};

/// xi of each of `cells` with the PCA on demand: RegionFeatureEvaluator::Evaluate once.
/// Throws InputError for a bad radius; precondition: every cell on the map (checked).
std::vector<std::optional<FeatureVector>> ComputeFeatureVectors(const ElevationMap& map,
                                                                const std::vector<CellIndex>& cells,
                                                                const Eigen::Vector2d& p_W_default,
                                                                double heading_rad,
                                                                const FeatureOptions& options = {});

}  // namespace foothold
