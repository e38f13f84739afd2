#include "foothold/base/statistics.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "foothold/base/error.h"

namespace foothold {
namespace {

void RequireDof(int dof) {
  if (dof < 1 || dof > 100) {
    throw UsageError("chi-square: degrees of freedom must be 1 to 100, got " + std::to_string(dof));
  }
}

}  // namespace

double ChiSquareCdf(double x, int dof) {
  RequireDof(dof);
  if (std::isnan(x)) throw UsageError("chi-square: x is not a number");
  if (x <= 0.0) return 0.0;
  if (std::isinf(x)) return 1.0;
  const double h = 0.5 * x;
  // P(k/2, h), the regularised lower gamma function, built up from k = 1 or 2 by
  // P(a + 1, h) = P(a, h) - h^a e^-h / Gamma(a + 1).
  double a = (dof % 2 == 0) ? 1.0 : 0.5;
  double cdf = (dof % 2 == 0) ? -std::expm1(-h) : std::erf(std::sqrt(h));
  // term = h^a e^-h / Gamma(a + 1), for the current a.
  double term = (dof % 2 == 0) ? h * std::exp(-h) : std::sqrt(h) * std::exp(-h) / std::tgamma(1.5);
  for (int k = (dof % 2 == 0) ? 2 : 1; k < dof; k += 2) {
    cdf -= term;
    a += 1.0;
    term *= h / a;
  }
  return std::min(1.0, std::max(0.0, cdf));
}

double ChiSquareQuantile(double p, int dof) {
  RequireDof(dof);
  if (!(p > 0.0 && p < 1.0)) {
    throw UsageError("chi-square: the probability must lie in (0, 1), got " + std::to_string(p));
  }
  double lo = 0.0, hi = static_cast<double>(dof) + 10.0;
  while (ChiSquareCdf(hi, dof) < p) hi *= 2.0;
  while (hi - lo > 1e-12 * hi) {
    const double mid = 0.5 * (lo + hi);
    (ChiSquareCdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace foothold
