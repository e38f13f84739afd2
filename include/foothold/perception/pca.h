#pragma once
/// @file
/// The result of the PCA of Section 3.2 (Eq. 13-18) over one cell's neighbourhood, and the one
/// validity rule shared by the reference and the fast implementation (docs/FEATURES.md).
/// Definitions and numerics: docs/FEATURES.md.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string_view>

#include "foothold/base/enum_names.h"

namespace foothold {

/// Why a PCA result is (in)valid.
enum class PcaStatus : std::uint8_t {
  kValid = 0,         ///< Normal and curvature are defined.
  kTooFewPoints = 1,  ///< Fewer than 3 points in the neighbourhood (docs/FEATURES.md, "Validity").
  kDegenerate = 2,    ///< Points on a line or a single spot (kPcaDegenerateRelative).
};

/// The names of the PcaStatus values, one per value, in the order messages list them.
inline constexpr EnumNameTable<PcaStatus, 3> kPcaStatusNames{
    {{PcaStatus::kValid, "valid"},
     {PcaStatus::kTooFewPoints, "too_few_points"},
     {PcaStatus::kDegenerate, "degenerate"}}};

/// "valid", "too_few_points" or "degenerate".
std::string_view PcaStatusName(PcaStatus status);

/// Normal and curvature of one cell for one radius (Eq. 17-18). When `valid` is false the normal
/// and curvature hold NaN: there is no default normal (docs/FEATURES.md, "Validity"); look at
/// `status`.
struct PcaResult {
  bool valid{false};  ///< status == kValid.
  PcaStatus status{PcaStatus::kTooFewPoints};
  std::uint32_t points{0};  ///< w of Eq. 12: points in the neighbourhood.
  /// Unit normal alpha_1 of Eq. 17 in the world frame, oriented so that n_z >= 0 (docs/FEATURES.md,
  /// "PCA"); a horizontal normal (|n_z| <= kPcaHorizontalNormal) has n_x > 0, or n_y > 0 if n_x ~
  /// 0.
  Eigen::Vector3d normal{Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN())};
  /// C_urv = l1 / sqrt(l1^2 + l2^2 + l3^2) of Eq. 18, in [0, 1/sqrt(3)]; dimensionless.
  double curvature{std::numeric_limits<double>::quiet_NaN()};
};

/// The degeneracy rule of docs/FEATURES.md, "Validity" ("second-smallest eigenvalue > 0"), made
/// robust to rounding: a neighbourhood of w points is degenerate when
///   l2 <= kPcaDegenerateRelative * trace(A^T A) + w * kPcaDegenerateSpread_m^2,
/// i.e. when the RMS spread of the points about their best line, sqrt(l2 / w) or less, is below
/// 1e-5 of their total spread or below 0.1 mm -- ten times below the noise of a depth sensor, so
/// such points are a line (a single lidar scan line, a row of a voxel lattice) or one spot, and
/// their "normal" is noise. Exactly collinear or coincident points have l2 = 0. The fast path's
/// rounding of A^T A is about eps * (z - z_ref)^2 per point, so both paths classify alike, and
/// the error of a valid normal, that rounding over l2 - l1, stays below 1e-6 rad for heights
/// within metres of z_ref (docs/FEATURES.md).
inline constexpr double kPcaDegenerateRelative = 1e-10;
/// Absolute part of the degeneracy rule: RMS spread about the best line [m].
inline constexpr double kPcaDegenerateSpread_m = 1e-4;
/// Below this |n_z| a normal counts as horizontal (a vertical surface) and is oriented by its
/// horizontal part, since rounding alone decides the sign of n_z there (docs/FEATURES.md).
inline constexpr double kPcaHorizontalNormal = 1e-6;

/// Minimum number of points for a PCA (docs/FEATURES.md, "Validity").
inline constexpr std::uint32_t kPcaMinPoints = 3;

namespace internal {

/// Builds the PcaResult from the eigen decomposition of the scatter matrix A^T A (Eq. 15):
/// eigenvalues `l1 <= l2 <= l3`, the unit eigenvector `v1` of l1 (unit length is a precondition,
/// not re-normalised), `trace` and `frobenius` the
/// trace and Frobenius norm of A^T A. Applies the one validity rule (count, then degeneracy),
/// orients the normal (n_z >= 0; horizontal normals by n_x, then n_y) and evaluates Eq. 18
/// as l1 / frobenius (equal to l1 / sqrt(l1^2 + l2^2 + l3^2); a negative l1 from rounding is
/// taken as 0). Both implementations call this, so they cannot disagree on the rule.
PcaResult FinishPca(std::uint32_t points, double l1, double l2, double l3,
                    const Eigen::Vector3d& v1, double trace, double frobenius);

/// A PcaResult with `points` and an invalid `status` (NaN normal and curvature).
PcaResult InvalidPca(std::uint32_t points, PcaStatus status);

}  // namespace internal
}  // namespace foothold
