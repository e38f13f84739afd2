#include "foothold/base/statistics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "foothold/base/error.h"

namespace foothold {
namespace {

// The chi-square density, for the slow reference below.
double Density(double x, int dof) {
  const double k = 0.5 * dof;
  return std::exp((k - 1.0) * std::log(x) - 0.5 * x - k * std::log(2.0) - std::lgamma(k));
}

// P(X <= x) by Simpson's rule on the density (after x = s^2 for the odd shapes' singularity).
double SlowCdf(double x, int dof) {
  const int n = 20000;
  const double top = std::sqrt(x);
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double s = top * i / n;
    const double f =
        s == 0.0 ? (dof == 1 ? 2.0 / std::sqrt(2.0 * M_PI) : 0.0) : 2.0 * s * Density(s * s, dof);
    sum += f * (i == 0 || i == n ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0));
  }
  return sum * top / n / 3.0;
}

TEST(ChiSquare, CdfMatchesTheIntegralOfTheDensity) {
  for (int dof = 1; dof <= 9; ++dof) {
    for (double x : {0.1, 0.7, 2.0, 5.5, 12.0, 25.0}) {
      EXPECT_NEAR(ChiSquareCdf(x, dof), SlowCdf(x, dof), 1e-9) << dof << " " << x;
    }
  }
  EXPECT_EQ(ChiSquareCdf(0.0, 3), 0.0);
  EXPECT_EQ(ChiSquareCdf(-1.0, 3), 0.0);
}

TEST(ChiSquare, QuantilesOfTheTables) {
  // The 0.999 and 0.95 quantiles as printed in standard tables (3 decimals).
  const double q999[] = {10.828, 13.816, 16.266, 18.467, 20.515, 22.458};
  const double q95[] = {3.841, 5.991, 7.815, 9.488, 11.070, 12.592};
  for (int dof = 1; dof <= 6; ++dof) {
    EXPECT_NEAR(ChiSquareQuantile(0.999, dof), q999[dof - 1], 5e-4) << dof;
    EXPECT_NEAR(ChiSquareQuantile(0.95, dof), q95[dof - 1], 5e-4) << dof;
    EXPECT_NEAR(ChiSquareCdf(ChiSquareQuantile(0.3, dof), dof), 0.3, 1e-10);
  }
}

TEST(ChiSquare, RefusesBadArguments) {
  EXPECT_THROW(ChiSquareCdf(1.0, 0), UsageError);
  EXPECT_THROW(ChiSquareCdf(NAN, 2), UsageError);
  EXPECT_THROW(ChiSquareQuantile(1.0, 2), UsageError);
  EXPECT_THROW(ChiSquareQuantile(0.5, 101), UsageError);
}

}  // namespace
}  // namespace foothold
