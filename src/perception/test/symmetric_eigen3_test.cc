#include "foothold/perception/symmetric_eigen3.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <random>

#include "foothold_testing/test_clouds.h"

namespace foothold {
namespace {

// A = R diag(l) R^T with a seeded random rotation.
Eigen::Matrix3d WithSpectrum(const Eigen::Vector3d& l, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  const Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
  return r * l.asDiagonal() * r.transpose();
}

// Compares with Eigen's iterative solver. The tolerances follow the conditioning (measured, then
// set about ten times above): a root of the cubic moves by rounding / |f'(root)|, so l1 carries
// eps |A|^3 / ((l2 - l1)(l3 - l1)); l2, l3 from the deflated quadratic carry eps |A|^2 / (l3 - l2)
// plus l1's error (sqrt(eps) |A| when they coincide); the eigenvector eps |A| / (l2 - l1).
// `check_vector` is false where l1 is (nearly) double and its eigenvector not defined.
void ExpectMatchesEigen(const Eigen::Matrix3d& a, bool check_vector, const std::string& label) {
  const auto e =
      internal::SolveSymmetricEigen3(a(0, 0), a(0, 1), a(0, 2), a(1, 1), a(1, 2), a(2, 2));
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> ref(a);
  const Eigen::Vector3d l = ref.eigenvalues();
  const double scale = std::max(l.cwiseAbs().maxCoeff(), 1e-300);
  constexpr double kEps = 2.2e-16;
  const double g12 = std::max(l(1) - l(0), 1e-8 * scale);
  const double g13 = std::max(l(2) - l(0), 1e-8 * scale);
  const double g23 = std::max(l(2) - l(1), 1e-8 * scale);
  const double tol1 = 10 * kEps * (scale + scale * scale * scale / (g12 * g13));
  // l2, l3 also inherit l1's error through the deflation.
  const double tol23 = 10 * kEps * (scale + scale * scale / g23) + tol1 * (1 + scale / g23);
  // Jacobi is backward stable: every eigenvalue to rounding of |A|.
  const double jacobi_tol = 10 * kEps * scale;
  EXPECT_NEAR(e.l1, l(0), e.used_jacobi ? jacobi_tol : tol1) << label;
  EXPECT_NEAR(e.l2, l(1), e.used_jacobi ? jacobi_tol : tol23) << label;
  EXPECT_NEAR(e.l3, l(2), e.used_jacobi ? jacobi_tol : tol23) << label;
  EXPECT_LE(e.l1, e.l2);
  EXPECT_LE(e.l2, e.l3);
  EXPECT_NEAR(e.v1.norm(), 1.0, 1e-14);
  // Residual of the eigenpair: |A v - l1 v| at rounding level relative to |A| over the gap.
  EXPECT_LE((a * e.v1 - e.l1 * e.v1).norm(), 10 * kEps * scale * scale / g12 + tol1) << label;
  if (check_vector) {
    const Eigen::Vector3d r = ref.eigenvectors().col(0);
    const double angle = std::min(test::AngleBetween(e.v1, r), test::AngleBetween(-e.v1, r));
    EXPECT_LE(angle, 10 * kEps * scale / g12 + tol1 / g12) << label;
  }
}

TEST(SymmetricEigen3, MatchesEigenOnWellSeparatedSpectra) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    Eigen::Vector3d l(u(rng), u(rng), u(rng));
    std::sort(l.data(), l.data() + 3);
    if (l(1) - l(0) < 1e-3) continue;  // the near-double case is the next tests' subject
    ExpectMatchesEigen(WithSpectrum(l * 1e-3, rng), true, "random " + std::to_string(k));
  }
}

TEST(SymmetricEigen3, TerrainLikeSpectra) {
  // Flat ground: l1 ~ 0, l2 ~ l3 (acos near -1): the smallest pair must stay exact.
  std::mt19937_64 rng(12);
  for (double l1 : {0.0, 1e-12, 1e-8, 1e-5, 1e-3}) {
    for (double split : {0.0, 1e-12, 1e-6, 1e-2}) {
      const Eigen::Vector3d l(l1, 0.25, 0.25 * (1 + split));
      ExpectMatchesEigen(WithSpectrum(l, rng), true,
                         "l1 " + std::to_string(l1) + " split " + std::to_string(split));
    }
  }
}

TEST(SymmetricEigen3, NearDegenerateSmallestPairUsesJacobi) {
  std::mt19937_64 rng(13);
  for (double gap : {0.0, 1e-14, 1e-10, 1e-7, 5e-5}) {
    const Eigen::Vector3d l(0.01, 0.01 + gap, 1.0);
    const Eigen::Matrix3d a = WithSpectrum(l, rng);
    const auto e =
        internal::SolveSymmetricEigen3(a(0, 0), a(0, 1), a(0, 2), a(1, 1), a(1, 2), a(2, 2));
    EXPECT_TRUE(e.used_jacobi) << gap;
    // The eigenvector of a (near-)double eigenvalue is not defined; the values still are.
    ExpectMatchesEigen(a, false, "gap " + std::to_string(gap));
  }
  // Rank 1 (collinear points) and rank 0.
  ExpectMatchesEigen(WithSpectrum({0, 0, 2.0}, rng), false, "rank 1");
  const auto zero = internal::SolveSymmetricEigen3(0, 0, 0, 0, 0, 0);
  EXPECT_EQ(zero.l3, 0.0);
  const auto iso = internal::SolveSymmetricEigen3(2, 0, 0, 2, 0, 2);
  EXPECT_EQ(iso.l1, 2.0);
  EXPECT_EQ(iso.l3, 2.0);
}

TEST(SymmetricEigen3, DiagonalIsExact) {
  const auto e = internal::SolveSymmetricEigen3(3, 0, 0, 1, 0, 2);
  EXPECT_EQ(e.l1, 1.0);
  EXPECT_EQ(e.l2, 2.0);
  EXPECT_EQ(e.l3, 3.0);
  EXPECT_EQ(e.v1, Eigen::Vector3d(0, 1, 0));
}

TEST(SymmetricEigen3, JacobiMatchesEigen) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    Eigen::Vector3d l(u(rng), u(rng), u(rng));
    std::sort(l.data(), l.data() + 3);
    const Eigen::Matrix3d a = WithSpectrum(l, rng);
    const auto e =
        internal::SolveSymmetricEigen3Jacobi(a(0, 0), a(0, 1), a(0, 2), a(1, 1), a(1, 2), a(2, 2));
    EXPECT_NEAR(e.l1, l(0), 1e-14);
    EXPECT_NEAR(e.l2, l(1), 1e-14);
    EXPECT_NEAR(e.l3, l(2), 1e-14);
    EXPECT_LE((a * e.v1 - e.l1 * e.v1).norm(), 1e-14);
  }
}

}  // namespace
}  // namespace foothold
