#pragma once
/// @file
/// Distribution functions the library's tests of consistency need: the chi-square distribution
/// of a squared Mahalanobis distance (the pose filter's gate).

namespace foothold {

/// P(X <= x) for X chi-square with `dof` degrees of freedom (1 to 100), in closed form: the
/// finite series of the regularised gamma function for integer and half-integer shapes. 0 for
/// x <= 0. Throws UsageError for another `dof` or a non-finite x.
double ChiSquareCdf(double x, int dof);

/// The x with ChiSquareCdf(x, dof) = p, for p in (0, 1) (bisection to a relative 1e-12). Throws
/// UsageError for p outside (0, 1) or `dof` outside 1 to 100.
double ChiSquareQuantile(double p, int dof);

}  // namespace foothold
