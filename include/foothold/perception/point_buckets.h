#pragma once
/// @file
/// The points of a cloud sorted into the cells of a grid (P_L^ij of Eq. 8), kept for the
/// reference PCA of Fig. 5, which gathers the points themselves. The fast path never needs them.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "foothold/base/geometry.h"
#include "foothold/io/point_cloud.h"
#include "foothold/perception/elevation_map.h"

namespace foothold {

/// Per-cell point lists of a cloud on a grid, stored contiguously (compressed rows).
class PointBuckets {
 public:
  /// Sorts the points of `cloud` into the cells of `geometry` with GridGeometry::CellAt, the same
  /// assignment ElevationMap::AddPoint makes. Points outside `crop` (xmin, xmax, ymin, ymax, zmin,
  /// zmax [m], as MapOptions::crop) or outside the grid are left out and counted in dropped().
  PointBuckets(const GridGeometry& geometry, const PointCloud& cloud,
               const std::optional<std::array<double, 6>>& crop = std::nullopt);

  const GridGeometry& geometry() const { return geometry_; }
  /// The points (world frame [m]) in cell c; precondition geometry().Contains(c) (checked).
  std::span<const Eigen::Vector3d> points(CellIndex c) const;
  /// Number of points in cell c.
  std::uint32_t count(CellIndex c) const { return static_cast<std::uint32_t>(points(c).size()); }
  /// Total number of points kept.
  std::size_t size() const { return points_.size(); }
  /// Points of the cloud left out (outside the crop box or the grid).
  std::size_t dropped() const { return dropped_; }
  /// True when every cell holds as many points as `map` counts there and the grids agree, i.e.
  /// these buckets were built from the cloud `map` was built from.
  bool Matches(const ElevationMap& map) const;

 private:
  GridGeometry geometry_;
  std::vector<std::size_t> offsets_;  // cell_count() + 1 entries
  std::vector<Eigen::Vector3d> points_;
  std::size_t dropped_{0};
};

}  // namespace foothold
