#pragma once
/// @file
/// A plain point cloud in a frame whose z axis points up (anti-parallel to gravity, Section 3.1).

#include <Eigen/Core>
#include <vector>

namespace foothold {

/// Largest |x|, |y| or |z| of a point foothold accepts [m]: 1000 km, far beyond any mapped
/// terrain, yet small enough that squares and sums of coordinates stay finite and a coordinate
/// keeps a resolution of 1.2e-10 m (its double ulp), so cells of 1 mm are exact. Point cloud
/// readers and BuildElevationMap reject a point beyond it (docs/POINT_CLOUDS.md).
inline constexpr double kMaxPointCoordinateM = 1e6;

/// A set of 3D points P_L (Eq. 6) in metres. Readers guarantee every point is finite and within
/// kMaxPointCoordinateM.
struct PointCloud {
  std::vector<Eigen::Vector3d> points;

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
};

/// Axis-aligned bounds of a non-empty cloud.
struct CloudBounds {
  Eigen::Vector3d min;
  Eigen::Vector3d max;
};

/// Bounds of `cloud`; precondition: the cloud is not empty (checked).
CloudBounds ComputeBounds(const PointCloud& cloud);

}  // namespace foothold
