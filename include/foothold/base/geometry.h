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

/// Radians per degree, pi / 180, for a conversion by one multiplication (one rounding). Not
/// always the same double as DegToRad's (deg * pi) / 180: the odometry noise model and the pose
/// file's angles were recorded with these factors, and keep them.
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
/// Degrees per radian, 180 / pi (see kRadPerDeg).
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

/// std::remainder(x, 2 pi) [rad], the representative of x modulo 2 pi nearest 0: x itself when
/// |x| <= pi (the quotient rounds to 0, a tie to the even 0), without the division.
inline double RemainderTwoPi(double x) {
  return std::abs(x) <= std::numbers::pi ? x : std::remainder(x, 2.0 * std::numbers::pi);
}

/// Planar pose of the robot body in the world (map) frame W.
struct BodyPose2 {
  /// Body centre O_c projected onto the ground plane, world frame [m].
  Eigen::Vector2d p_W_center{0.0, 0.0};
  /// Walking direction D measured from +x counter-clockwise [rad] (docs/ROBOT.md, "Frames").
  double heading_rad{0.0};
  /// Trunk pitch about its own y axis (to the left) [rad], right-handed: positive tips the nose
  /// down, so a trunk climbing stairs along D has a negative pitch. 0: level (the paper's trunk).
  double pitch_rad{0.0};
  /// Trunk roll about its own x axis (along D) [rad], right-handed: positive lowers the right
  /// side. The body frame is R = Rz(heading) Ry(pitch) Rx(roll) (docs/ROBOT.md, "Frames").
  double roll_rad{0.0};

  /// Unit walking direction D in the world frame.
  Eigen::Vector2d direction() const { return {std::cos(heading_rad), std::sin(heading_rad)}; }
  /// Unit vector to the left of D.
  Eigen::Vector2d left() const { return {-std::sin(heading_rad), std::cos(heading_rad)}; }
  /// True when the trunk is level (pitch and roll zero).
  bool level() const { return pitch_rad == 0.0 && roll_rad == 0.0; }
  /// The body frame's orientation in the world, Rz(heading) Ry(pitch) Rx(roll).
  Eigen::Matrix3d Rotation() const {
    const double ch = std::cos(heading_rad), sh = std::sin(heading_rad);
    const double cp = std::cos(pitch_rad), sp = std::sin(pitch_rad);
    const double cr = std::cos(roll_rad), sr = std::sin(roll_rad);
    Eigen::Matrix3d r;
    r << ch * cp, ch * sp * sr - sh * cr, ch * sp * cr + sh * sr,  //
        sh * cp, sh * sp * sr + ch * cr, sh * sp * cr - ch * sr,   //
        -sp, cp * sr, cp * cr;
    return r;
  }
};

/// 2D rotation R_2d(alpha) of Eq. 5 (counter-clockwise by `alpha_rad`).
inline Eigen::Matrix2d Rotation2d(double alpha_rad) {
  Eigen::Matrix2d r;
  r << std::cos(alpha_rad), -std::sin(alpha_rad), std::sin(alpha_rad), std::cos(alpha_rad);
  return r;
}

/// Index of a grid cell: i along x (column), j along y (row), both 0-based (docs/MAP_FORMAT.md,
/// "The grid"). A distinct type so that a cell index is never mistaken for a position.
struct CellIndex {
  int i{0};
  int j{0};
  friend bool operator==(const CellIndex&, const CellIndex&) = default;
};

}  // namespace foothold
