#pragma once
/// @file
/// Closed-form eigen decomposition of a symmetric positive semi-definite 3x3 matrix, the hot
/// inner step of the fast PCA (Eq. 16). The smallest eigenvalue l1 is the smallest root of the
/// characteristic cubic, reached by Halley's iteration from the lower bound det / (sum of the
/// principal minors); its eigenvector is the best-conditioned cross product of two rows of
/// (C - l1 I); l2 and l3 are the roots of the deflated quadratic. l1 and its eigenvector are
/// accurate to rounding (relative to |C| and to the gap l2 - l1); l2 and l3 are too except where
/// they nearly coincide (flat ground), where they carry about sqrt(eps) |C| -- the fast PCA uses
/// them only for the degeneracy test, which looks at a small l2. When l1 and l2 are close (or
/// the matrix has rank one) the cubic's root is ill-conditioned, so a cyclic Jacobi iteration
/// takes over. docs/FEATURES.md has the measured accuracy.

#include <Eigen/Core>

namespace foothold::internal {

/// Eigenvalues in ascending order and the unit eigenvector of the smallest.
struct SymmetricEigen3Result {
  double l1{0}, l2{0}, l3{0};   ///< l1 <= l2 <= l3, in the units of the matrix.
  Eigen::Vector3d v1{0, 0, 1};  ///< Unit eigenvector of l1 (sign arbitrary).
  bool used_jacobi{false};      ///< True when the near-degenerate fallback ran.
};

/// Relative gap (l2 - l1) / (l3 - l1) below which SolveSymmetricEigen3 switches to Jacobi.
inline constexpr double kEigenJacobiGap = 1e-4;
/// c1 (the sum of the principal 2x2 minors, l1 l2 + l1 l3 + l2 l3) at or below this times
/// trace^2 means rank one at rounding level: Jacobi.
inline constexpr double kEigenRankTwoFloor = 1e-20;
/// Halley steps before the Jacobi fallback.
inline constexpr int kEigenMaxHalleySteps = 12;
/// A Halley step at most this times the trace ends the iteration (a few ulps).
inline constexpr double kEigenHalleyTolerance = 1e-15;

/// Eigen decomposition of the symmetric matrix with upper triangle a00 a01 a02 a11 a12 a22.
/// Precondition: finite entries of a positive semi-definite matrix (a scatter matrix). Falls back
/// to Jacobi when (l2 - l1) < kEigenJacobiGap * (l3 - l1), on rank one, or when the iteration
/// does not settle.
SymmetricEigen3Result SolveSymmetricEigen3(double a00, double a01, double a02, double a11,
                                           double a12, double a22);

/// Cyclic Jacobi eigen decomposition of the same matrix (accurate to rounding for any spectrum).
SymmetricEigen3Result SolveSymmetricEigen3Jacobi(double a00, double a01, double a02, double a11,
                                                 double a12, double a22);

}  // namespace foothold::internal
