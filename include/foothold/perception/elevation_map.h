#pragma once
/// @file
/// The 2.5D elevation map of Section 3.1 (Eq. 6-11), with the per-cell point moments that make
/// PCA over any neighbourhood possible without a second pass over the points.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/base/enum_names.h"
#include "foothold/base/geometry.h"
#include "foothold/io/point_cloud.h"

namespace foothold {

/// Geometry of a regular grid: cell (i, j) covers
/// [x0 + i res, x0 + (i+1) res) x [y0 + j res, y0 + (j+1) res) (Eq. 9, 0-based, docs/MAP_FORMAT.md,
/// "The grid").
struct GridGeometry {
  Eigen::Vector2d origin{0.0, 0.0};  ///< (x0, y0) [m]: the cloud's min x, y by default (Eq. 7).
  double resolution_m{0.01};         ///< Cell side [m] (Delta_x = Delta_y).
  int cols{0};                       ///< Number of cells along x (index i).
  int rows{0};                       ///< Number of cells along y (index j).

  /// Cell containing world point p (docs/MAP_FORMAT.md, "The grid": floor((x - x0)/res + 1e-9)), or
  /// nullopt when outside the grid.
  std::optional<CellIndex> CellAt(const Eigen::Vector2d& p_W) const;
  /// Cell index without a bounds check (may be negative or beyond cols/rows).
  CellIndex UncheckedCellAt(const Eigen::Vector2d& p_W) const;
  /// Centre of cell c: (x0 + (i + 0.5) res, y0 + (j + 0.5) res) [m].
  Eigen::Vector2d CellCenter(CellIndex c) const;
  /// True when 0 <= i < cols and 0 <= j < rows.
  bool Contains(CellIndex c) const { return c.i >= 0 && c.j >= 0 && c.i < cols && c.j < rows; }
  /// Row-major linear index j * cols + i; precondition Contains(c).
  std::size_t Linear(CellIndex c) const {
    return static_cast<std::size_t>(c.j) * static_cast<std::size_t>(cols) +
           static_cast<std::size_t>(c.i);
  }
  std::size_t cell_count() const {
    return static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows);
  }
};

/// Raw point moments of one cell, in a local frame: x, y relative to the cell centre and z
/// relative to the map's reference height z_ref. Local frames keep the sums small, so a map far
/// from the world origin loses no precision (docs/FEATURES.md, "Validity" needs exact PCA from
/// these).
struct CellMoments {
  std::uint32_t count{0};         ///< m = |P_L^ij| (Eq. 8).
  double sx{0}, sy{0}, sz{0};     ///< Sums of the local coordinates.
  double sxx{0}, sxy{0}, sxz{0};  ///< Sums of the local second moments.
  double syy{0}, syz{0}, szz{0};
};

/// Bytes per cell that the features of a map allocate beside it: FeatureMap holds one PcaResult
/// (48 bytes) per cell for each of its two radii (Section 4.2). foothold::planning checks this
/// figure against sizeof(PcaResult) at compile time.
inline constexpr std::size_t kFeatureBytesPerCell = 96;
/// Bytes per cell of a map and its features: CellMoments (80) + kFeatureBytesPerCell (96).
inline constexpr std::size_t kMapBytesPerCell = sizeof(CellMoments) + kFeatureBytesPerCell;
/// Memory a map and its features may take [bytes]: 4 GiB. The cell limit follows from it, so every
/// reader and writer of a grid (clouds, images, map files, figures) is bounded by bytes: a map at
/// the limit takes at most 2.3 GB as a file (72 + 92 bytes a cell, docs/MAP_FORMAT.md), under the
/// 4 GiB a file may have (kMaxReadFileBytes), and about 3 GB while it is built. See
/// docs/MAP_FORMAT.md, "Size limit".
inline constexpr std::uint64_t kMaxMapBytes = std::uint64_t{1} << 32;
/// Largest grid foothold builds or loads [cells]: kMaxMapBytes / kMapBytesPerCell = 24,403,223
/// (49 m x 49 m at 1 cm; a real map is far smaller).
inline constexpr std::uint64_t kMaxMapCells = kMaxMapBytes / kMapBytesPerCell;

/// Throws InputError unless a grid of `cols` x `rows` cells (counted as doubles, so any size
/// can be checked before it is converted or allocated) fits kMaxMapCells. The message names
/// `what`, the extent `span_x_m` x `span_y_m` [m], the resolution, the cell count, the memory it
/// would need and the limit in bytes, and tells the user to crop or coarsen.
void RequireGridWithinLimit(double cols, double rows, double span_x_m, double span_y_m,
                            double resolution_m, const std::string& what);

/// Where the height of a cell comes from (docs/MAP_FORMAT.md, "Filled layer").
enum class CellSource : std::uint8_t {
  kUnknown = 0,   ///< No point and not filled: no height.
  kMeasured = 1,  ///< At least one point fell into it (V_G = 1, Eq. 11): G of Eq. 10.
  kFilled = 2,    ///< No point, but inside a hole that FillHoles filled: an inpainted height.
};

/// The names of the CellSource values, one per value, in the order messages list them.
inline constexpr EnumNameTable<CellSource, 3> kCellSourceNames{{{CellSource::kUnknown, "unknown"},
                                                                {CellSource::kMeasured, "measured"},
                                                                {CellSource::kFilled, "filled"}}};

/// "unknown", "measured" or "filled".
std::string_view CellSourceName(CellSource source);

/// The 2.5D elevation map: a grid of cells, each with its point count, mean elevation G(i, j)
/// (Eq. 10), valid flag V_G (Eq. 11) and point moments, and beside them an optional filled layer:
/// inpainted heights of unmeasured cells inside small holes (FillHoles). The two layers are kept
/// apart: a filled cell is never valid and never has points.
class ElevationMap {
 public:
  ElevationMap() = default;
  /// An empty map (no points in any cell) with geometry `g` and reference height `z_ref` [m].
  ElevationMap(const GridGeometry& g, double z_ref);

  const GridGeometry& geometry() const { return geometry_; }
  int cols() const { return geometry_.cols; }
  int rows() const { return geometry_.rows; }
  double resolution_m() const { return geometry_.resolution_m; }
  /// Reference height of the moments' local z [m].
  double z_ref() const { return z_ref_; }

  /// Adds one point (world frame) to its cell; returns false (and adds nothing) when it lies
  /// outside the grid.
  bool AddPoint(const Eigen::Vector3d& p_W);

  /// Moments of cell c; precondition geometry().Contains(c) (checked).
  const CellMoments& moments(CellIndex c) const;
  /// Direct access by linear index (hot loops).
  const std::vector<CellMoments>& all_moments() const { return cells_; }
  std::vector<CellMoments>& mutable_moments() { return cells_; }

  /// V_G(i, j) of Eq. 11: true when at least one point fell into the cell.
  bool valid(CellIndex c) const { return moments(c).count > 0; }
  /// Number of points in cell c.
  std::uint32_t point_count(CellIndex c) const { return moments(c).count; }
  /// G(i, j) of Eq. 10 [m], or nullopt for an invalid cell.
  std::optional<double> elevation(CellIndex c) const;
  /// Elevation of the cell under world point p [m]; nullopt outside the map or on an invalid cell.
  std::optional<double> ElevationAt(const Eigen::Vector2d& p_W) const;
  /// Number of valid cells.
  std::size_t valid_cell_count() const;
  /// Min and max elevation over valid cells; nullopt if no cell is valid.
  std::optional<std::pair<double, double>> ElevationRange() const;

  /// Whether cell c is measured, filled or unknown; precondition geometry().Contains(c) (checked).
  CellSource source(CellIndex c) const;
  /// The filled height of cell c [m]: nullopt unless source(c) is kFilled.
  std::optional<double> filled_elevation(CellIndex c) const;
  /// The height of cell c [m] from either layer: G (Eq. 10) when measured, the filled height when
  /// filled, nullopt when unknown. The features use it where the paper needs a height that no
  /// point gives (docs/FEATURES.md); the measured layer alone is elevation().
  std::optional<double> ground_elevation(CellIndex c) const;
  /// ground_elevation by linear index (GridGeometry::Linear), NaN when unknown; unchecked.
  double GroundElevationLinear(std::size_t k) const {
    const CellMoments& m = cells_[k];
    if (m.count > 0) return MeanHeight(m);
    return filled_.empty() ? kUnknownHeight : filled_[k];
  }
  /// elevation by linear index (GridGeometry::Linear), NaN for an invalid cell; unchecked.
  double ElevationLinear(std::size_t k) const {
    const CellMoments& m = cells_[k];
    return m.count > 0 ? MeanHeight(m) : kUnknownHeight;
  }
  /// The filled layer: one height per cell [m], row-major, NaN where a cell is not filled; empty
  /// when no hole filling was done. A value under a measured cell is never used (source()).
  const std::vector<double>& filled_layer() const { return filled_; }
  /// Number of cells whose source() is kFilled.
  std::size_t filled_cell_count() const;
  /// The largest hole width the filled layer was made with [m] (MapOptions::fill_holes_m); 0 when
  /// the map has no filled layer.
  double fill_holes_m() const { return fill_holes_m_; }
  /// Installs a filled layer made for holes up to `max_width_m` wide [m]. `heights` has one value
  /// per cell, NaN where not filled; checked: the size, finite or NaN values, NaN on every
  /// measured cell (filling never writes into the measured layer), max_width_m > 0 and finite.
  void SetFilledLayer(std::vector<double> heights, double max_width_m);
  /// Removes the filled layer.
  void ClearFilledLayer();

 private:
  static constexpr double kUnknownHeight = std::numeric_limits<double>::quiet_NaN();
  /// G (Eq. 10) of a cell with points [m].
  double MeanHeight(const CellMoments& m) const { return z_ref_ + m.sz / m.count; }
  GridGeometry geometry_;
  double z_ref_{0.0};
  std::vector<CellMoments> cells_;
  std::vector<double> filled_;  // empty, or one per cell (NaN = not filled)
  double fill_holes_m_{0.0};
};

/// Default MapOptions::fill_holes_m [m]: holes up to 10 cm wide are filled. Chosen from the real
/// clouds of docs/REAL_DATA.md: the occlusion shadows behind stair risers seen by a depth camera
/// and the gaps between sparse lidar returns are at most a few cells wide at 2 cm, while the
/// trunk-sized unknown areas (beyond the sensor's view) are wider and stay unknown. The paper's
/// foot and its 2 cm / 5 cm neighbourhoods (Section 4.2) fit inside such a hole.
inline constexpr double kDefaultFillHolesM = 0.10;

/// Rule for the default grid origin, when MapOptions::origin is not given.
enum class OriginRule : std::uint8_t {
  /// The minimum x, y of the points (Eq. 7), except for points that lie on a lattice of the map's
  /// resolution (PointsOnGridLattice): then half a cell below the minimum, so that every lattice
  /// point lies at a cell centre and none on a cell border, where rounding would split the
  /// lattice's rows between cells and leave rows of cells empty (docs/MAP_FORMAT.md).
  kAuto = 0,
  /// Always the minimum x, y of the points: Eq. 7 literally.
  kMinimum = 1,
};

/// Options for building a map from a cloud.
struct MapOptions {
  double resolution_m{0.01};  ///< Cell side [m]; must be > 0. 1 cm as Table 6.
  /// Grid origin [m]; default min x, y of the (cropped) points (Eq. 7). Points below it in x or y
  /// are dropped as outside the grid; at least one point must remain (MapOriginProblem).
  std::optional<Eigen::Vector2d> origin;
  /// Crop box xmin, xmax, ymin, ymax, zmin, zmax [m]; points outside are dropped and counted.
  std::optional<std::array<double, 6>> crop;
  /// How the default origin is chosen when `origin` is not given.
  OriginRule origin_rule{OriginRule::kAuto};
  /// Holes up to this width are filled [m] (FillHoles); 0 fills nothing. Must be finite, >= 0.
  double fill_holes_m{kDefaultFillHolesM};
};

/// What happened to the points while building the map.
struct MapBuildStats {
  std::size_t points_in{0};        ///< Points given.
  std::size_t points_used{0};      ///< Points that went into a cell.
  std::size_t dropped_crop{0};     ///< Outside the crop box.
  std::size_t dropped_outside{0};  ///< Below the user-given origin (outside the grid).
  /// The default origin was moved half a cell below the minimum because the points lie on the
  /// grid's lattice (OriginRule::kAuto).
  bool lattice_origin{false};
  std::size_t filled_cells{0};   ///< Cells the hole filling gave a height (FillHoles).
  std::size_t unknown_cells{0};  ///< Cells left without a height (neither measured nor filled).
};

/// A built map with its statistics.
struct MapBuildResult {
  ElevationMap map;
  MapBuildStats stats;
};

/// Why grid origin `origin` [m] cannot map points whose bounds are `bounds`, as the end of a
/// sentence that names the origin ("leaves no point in the grid: ..."), or nullopt when it can: the
/// origin must lie at or below the maximum x and y of the points, and at least one point must
/// satisfy x >= origin x and y >= origin y (`points_in_grid` of them do). The text gives the
/// points' extent and the origin that keeps them all.
std::optional<std::string> MapOriginProblem(const Eigen::Vector2d& origin,
                                            const CloudBounds& bounds, std::size_t points_in_grid);

/// The points of a cloud that a map keeps (ComputeCroppedExtent).
struct CroppedExtent {
  CloudBounds bounds;                 ///< Bounds of the points inside the crop box [m].
  std::size_t kept{0};                ///< Points inside the crop box.
  std::size_t at_or_above_origin{0};  ///< Of those, points with x, y >= the origin.
};

/// Bounds of the points of `cloud` inside `crop` (all when nullopt), and how many of those lie at
/// or above `origin` in x and y (all when nullopt); nullopt when the crop keeps nothing.
/// @throws InputError naming `what` and the index for a non-finite point or one beyond
///   kMaxPointCoordinateM.
std::optional<CroppedExtent> ComputeCroppedExtent(const PointCloud& cloud,
                                                  const std::optional<std::array<double, 6>>& crop,
                                                  const std::optional<Eigen::Vector2d>& origin,
                                                  const std::string& what = "points");

/// True when the points of `cloud` inside `crop` lie on a lattice of spacing `resolution_m` (or a
/// multiple of it) through `min_xy`: at least 95 % of them (of at most 65,536 evenly spaced
/// samples) have x and y within 5 % of a cell of x_min + k res and y_min + k res. Voxel-filtered
/// clouds do; a scan's points do not (about 10 % of random points pass). Fewer than 64 points
/// (sampled) never count as a lattice.
bool PointsOnGridLattice(const PointCloud& cloud, const std::optional<std::array<double, 6>>& crop,
                         const Eigen::Vector2d& min_xy, double resolution_m);

/// Builds the elevation map of `cloud` (Section 3.1). The grid spans the (cropped) points from
/// the origin to their max x, y; its size is checked against kMaxMapCells before anything is
/// allocated. Throws InputError naming `what` (e.g. "point cloud 'scan.pcd'"; "points" for a
/// cloud from the API) when the resolution is not positive and finite, the origin is not finite
/// or leaves no point in the grid (MapOriginProblem), the cloud is empty, a point is not finite or
/// beyond kMaxPointCoordinateM, the crop keeps nothing, the grid would exceed kMaxMapCells, or
/// fill_holes_m is not a finite number >= 0. Holes up to fill_holes_m wide are then filled
/// (FillHoles) into the map's filled layer.
MapBuildResult BuildElevationMap(const PointCloud& cloud, const MapOptions& options,
                                 const std::string& what = "points");

}  // namespace foothold
