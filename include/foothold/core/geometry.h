#pragma once
/// @file
/// Small shared geometric types: angles, planar body pose, grid cell index.

#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace foothold {

/// Degrees to radians.
constexpr double DegToRad(double deg) {
  return deg * std::numbers::pi / 180.0;
}
/// Radians to degrees.
constexpr double RadToDeg(double rad) {
  return rad * 180.0 / std::numbers::pi;
}

/// Planar pose of the robot body in the world (map) frame W.
struct BodyPose2 {
  /// Body centre O_c projected onto the ground plane, world frame [m].
  Eigen::Vector2d p_W_center{0.0, 0.0};
  /// Walking direction D measured from +x counter-clockwise [rad] (DESIGN.md 3.1).
  double heading_rad{0.0};

  /// Unit walking direction D in the world frame.
  Eigen::Vector2d direction() const { return {std::cos(heading_rad), std::sin(heading_rad)}; }
  /// Unit vector to the left of D.
  Eigen::Vector2d left() const { return {-std::sin(heading_rad), std::cos(heading_rad)}; }
};

/// 2D rotation R_2d(alpha) of Eq. 5 (counter-clockwise by `alpha_rad`).
inline Eigen::Matrix2d Rotation2d(double alpha_rad) {
  Eigen::Matrix2d r;
  r << std::cos(alpha_rad), -std::sin(alpha_rad), std::sin(alpha_rad), std::cos(alpha_rad);
  return r;
}

/// Index of a grid cell: i along x (column), j along y (row), both 0-based (DESIGN.md 3.3).
/// A distinct type so that a cell index is never mistaken for a position.
struct CellIndex {
  int i{0};
  int j{0};
  friend bool operator==(const CellIndex&, const CellIndex&) = default;
};

}  // namespace foothold
