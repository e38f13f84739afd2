#pragma once
/// @file
/// atan2 without a library call, for the batched feature evaluation (region_features.h), where
/// the f2, f3 and f4 angles of every cell of a region are most of the work: the rational
/// approximation of the Cephes Mathematical Library's atan.c (S. L. Moshier, netlib.org/cephes),
/// accurate to about 1e-16 relative on |t| <= tan(pi/8), after an octant reduction that needs
/// one division and no branch. Within a few ulps of std::atan2 (tested); not bit-identical.

#include <cmath>
#include <numbers>

namespace foothold::internal {

/// atan(t) for |t| <= tan(pi/8) [rad] (Cephes atan.c, P(t^2) / Q(t^2)).
inline double AtanReduced(double t) {
  constexpr double kP0 = -8.750608600031904122785e-01, kP1 = -1.615753718733365076637e+01,
                   kP2 = -7.500855792314704667340e+01, kP3 = -1.228866684490136173410e+02,
                   kP4 = -6.485021904942025371773e+01;
  constexpr double kQ0 = 2.485846490142306297962e+01, kQ1 = 1.650270098316988542046e+02,
                   kQ2 = 4.328810604912902668951e+02, kQ3 = 4.853903996359136964868e+02,
                   kQ4 = 1.945506571482613964425e+02;
  const double z = t * t;
  const double p = (((kP0 * z + kP1) * z + kP2) * z + kP3) * z + kP4;
  const double q = ((((z + kQ0) * z + kQ1) * z + kQ2) * z + kQ3) * z + kQ4;
  return t + t * z * (p / q);
}

/// The angle of (x, y) from +x [rad], in [-pi, pi], as std::atan2(y, x) to a few ulps.
/// Precondition: (x, y) != (0, 0) and both finite.
inline double Atan2(double y, double x) {
  constexpr double kTanPi8 = 0.41421356237309504880;  // tan(pi/8) = sqrt(2) - 1
  const double ay = std::abs(y), ax = std::abs(x);
  // Octant: atan(lo / hi) in [0, pi/4], written as pi/4 + atan((lo - hi) / (lo + hi)) when
  // lo / hi > tan(pi/8), so that the argument stays within +-tan(pi/8).
  const bool swap = ay > ax;
  const double lo = swap ? ax : ay, hi = swap ? ay : ax;
  const bool upper = lo > kTanPi8 * hi;
  const double t = (upper ? lo - hi : lo) / (upper ? lo + hi : hi);
  double a = AtanReduced(t);
  if (upper) a += std::numbers::pi / 4.0;
  if (swap) a = std::numbers::pi / 2.0 - a;  // atan2(|y|, |x|) in [0, pi/2]
  if (x < 0.0) a = std::numbers::pi - a;
  return std::copysign(a, y);
}

}  // namespace foothold::internal
