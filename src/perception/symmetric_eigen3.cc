#include "foothold/perception/symmetric_eigen3.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace foothold::internal {

namespace {

// Sorts (value, vector) triples ascending and fills the result from the smallest.
SymmetricEigen3Result FromUnsorted(const double (&w)[3], const double (&v)[3][3], bool jacobi) {
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int a, int b) { return w[a] < w[b]; });
  SymmetricEigen3Result r;
  r.l1 = w[order[0]];
  r.l2 = w[order[1]];
  r.l3 = w[order[2]];
  r.v1 = Eigen::Vector3d(v[0][order[0]], v[1][order[0]], v[2][order[0]]).normalized();
  r.used_jacobi = jacobi;
  return r;
}

}  // namespace

SymmetricEigen3Result SolveSymmetricEigen3Jacobi(double a00, double a01, double a02, double a11,
                                                 double a12, double a22) {
  double a[3][3] = {{a00, a01, a02}, {a01, a11, a12}, {a02, a12, a22}};
  double v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  // Cyclic Jacobi (Golub & Van Loan, Alg. 8.5.3) with the stable rotation of Rutishauser; 3x3
  // converges quadratically, a handful of sweeps reach rounding level.
  for (int sweep = 0; sweep < 64; ++sweep) {
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    const double diag = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
    if (off == 0.0 || off <= 1e-36 * diag) break;
    for (int p = 0; p < 2; ++p) {
      for (int q = p + 1; q < 3; ++q) {
        const double apq = a[p][q];
        if (apq == 0.0) continue;
        const double theta = (a[q][q] - a[p][p]) / (2.0 * apq);
        const double t =
            (theta >= 0.0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0);
        const double s = t * c;
        const double tau = s / (1.0 + c);
        a[p][p] -= t * apq;
        a[q][q] += t * apq;
        a[p][q] = a[q][p] = 0.0;
        for (int k = 0; k < 3; ++k) {
          if (k != p && k != q) {
            const double akp = a[k][p];
            const double akq = a[k][q];
            a[k][p] = a[p][k] = akp - s * (akq + tau * akp);
            a[k][q] = a[q][k] = akq + s * (akp - tau * akq);
          }
          const double vkp = v[k][p];
          const double vkq = v[k][q];
          v[k][p] = vkp - s * (vkq + tau * vkp);
          v[k][q] = vkq + s * (vkp - tau * vkq);
        }
      }
    }
  }
  const double w[3] = {a[0][0], a[1][1], a[2][2]};
  return FromUnsorted(w, v, true);
}

SymmetricEigen3Result SolveSymmetricEigen3(double a00, double a01, double a02, double a11,
                                           double a12, double a22) {
  const double p1 = a01 * a01 + a02 * a02 + a12 * a12;
  if (p1 == 0.0) {
    // Already diagonal: the axes are the eigenvectors, exactly.
    const double w[3] = {a00, a11, a22};
    const double v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    return FromUnsorted(w, v, false);
  }
  // The smallest root of the characteristic polynomial f(l) = det(A - l I)
  // = c0 - c1 l + c2 l^2 - l^3. For a positive semi-definite A, f is convex and decreasing on
  // [0, l1], so the Newton step from 0, l = c0 / c1, is a lower bound; Halley's iteration
  // (cubic convergence) then reaches rounding level in one to three steps on terrain, where l1
  // is well below l2. This avoids the acos and cos of the trigonometric solution.
  const double c2 = a00 + a11 + a22;
  const double c1 = a00 * a11 - a01 * a01 + a00 * a22 - a02 * a02 + a11 * a22 - a12 * a12;
  const double c0 =
      a00 * (a11 * a22 - a12 * a12) - a01 * (a01 * a22 - a12 * a02) + a02 * (a01 * a12 - a11 * a02);
  if (!(c1 > kEigenRankTwoFloor * c2 * c2)) {
    // Rank one or zero (collinear or coincident points): l1 = l2 = 0, a double root.
    return SolveSymmetricEigen3Jacobi(a00, a01, a02, a11, a12, a22);
  }
  double l1 = c0 / c1;
  for (int iteration = 0;; ++iteration) {
    if (iteration == kEigenMaxHalleySteps)
      return SolveSymmetricEigen3Jacobi(a00, a01, a02, a11, a12, a22);
    const double f = c0 - l1 * (c1 - l1 * (c2 - l1));
    const double df = -c1 + l1 * (2.0 * c2 - 3.0 * l1);
    const double ddf = 2.0 * c2 - 6.0 * l1;
    const double step = 2.0 * f * df / (2.0 * df * df - f * ddf);
    l1 -= step;
    if (!(std::abs(step) > kEigenHalleyTolerance * c2)) break;  // also stops on NaN (checked below)
  }
  // l2, l3: the roots of f(l) / (l1 - l), l^2 - s l + t with s = l2 + l3, t = l2 l3; l3 by the
  // stable branch and l2 = t / l3, exact to rounding when l2 is small (the degeneracy test);
  // where l2 ~ l3 they carry a sqrt(eps) error that nothing uses.
  const double sum = c2 - l1;
  const double product = c1 - l1 * sum;
  const double l3 = 0.5 * (sum + std::sqrt(std::max(0.0, sum * sum - 4.0 * product)));
  const double l2 = product / l3;
  if (!std::isfinite(l1) || !(l2 - l1 >= kEigenJacobiGap * (l3 - l1))) {
    // l1 close to l2: the root and the cross product below are ill-conditioned.
    return SolveSymmetricEigen3Jacobi(a00, a01, a02, a11, a12, a22);
  }
  // Eigenvector of l1: orthogonal to the rows of A - l1 I; take the largest cross product.
  const Eigen::Vector3d r0(a00 - l1, a01, a02);
  const Eigen::Vector3d r1(a01, a11 - l1, a12);
  const Eigen::Vector3d r2(a02, a12, a22 - l1);
  const Eigen::Vector3d x01 = r0.cross(r1);
  const Eigen::Vector3d x02 = r0.cross(r2);
  const Eigen::Vector3d x12 = r1.cross(r2);
  const double n01 = x01.squaredNorm();
  const double n02 = x02.squaredNorm();
  const double n12 = x12.squaredNorm();
  SymmetricEigen3Result r;
  r.l1 = l1;
  r.l2 = std::clamp(l2, l1, l3);
  r.l3 = std::max(l3, r.l2);
  if (n01 >= n02 && n01 >= n12) {
    r.v1 = x01 * (1.0 / std::sqrt(n01));
  } else if (n02 >= n12) {
    r.v1 = x02 * (1.0 / std::sqrt(n02));
  } else {
    r.v1 = x12 * (1.0 / std::sqrt(n12));
  }
  return r;
}

}  // namespace foothold::internal
