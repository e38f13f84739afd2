#pragma once
/// @file
/// A plain point cloud in a frame whose z axis points up (anti-parallel to gravity, Section 3.1).

#include <Eigen/Core>
#include <vector>

namespace foothold {

/// A set of 3D points P_L (Eq. 6) in metres. Readers guarantee every point is finite.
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
