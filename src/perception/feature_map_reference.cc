// The reference PCA: Fig. 5 and Eq. 12-18 of the paper, literally, from the points.
#include <Eigen/Eigenvalues>
#include <cmath>

#include "foothold/base/error.h"
#include "foothold/perception/cell_disk.h"
#include "foothold/perception/feature_map.h"

namespace foothold {

namespace {

// Workspace reused across cells so the reference measures the method, not the allocator.
struct ReferenceWorkspace {
  std::vector<Eigen::Vector3d> points;         // P_ij^normal of Eq. 12
  Eigen::Matrix<double, Eigen::Dynamic, 3> a;  // A of Eq. 13
};

PcaResult ReferencePca(const ElevationMap& map, const PointBuckets& buckets, CellIndex cell,
                       double radius_m, ReferenceWorkspace& ws) {
  const GridGeometry& g = map.geometry();
  // Fig. 5: visit the cells around (i, j) and keep those whose centre lies within r
  // (docs/FEATURES.md, "Neighbourhood": r + 1e-9); add all their points to P_ij^normal.
  const double limit = radius_m + CellDisk::kToleranceM;
  const int reach = static_cast<int>(std::ceil(limit / g.resolution_m)) + 1;
  const Eigen::Vector2d center = g.CellCenter(cell);
  ws.points.clear();
  for (int j = cell.j - reach; j <= cell.j + reach; ++j) {
    for (int i = cell.i - reach; i <= cell.i + reach; ++i) {
      const CellIndex c{i, j};
      if (!g.Contains(c)) continue;
      if ((g.CellCenter(c) - center).norm() > limit) continue;
      for (const auto& p : buckets.points(c)) ws.points.push_back(p);
    }
  }
  const auto w = static_cast<std::uint32_t>(ws.points.size());
  if (w < kPcaMinPoints) return internal::InvalidPca(w, PcaStatus::kTooFewPoints);
  // Eq. 14: the mean; Eq. 13: A, the points minus the mean.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : ws.points) mean += p;
  mean /= static_cast<double>(w);
  ws.a.resize(w, 3);
  for (std::uint32_t k = 0; k < w; ++k) ws.a.row(k) = (ws.points[k] - mean).transpose();
  // Eq. 15: C = A^T A; Eq. 16: its eigen decomposition (Eigen's iterative QR, ascending order).
  const Eigen::Matrix3d c = ws.a.transpose() * ws.a;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(c);
  FOOTHOLD_CHECK(solver.info() == Eigen::Success, "eigen solver failed on " << c);
  const Eigen::Vector3d& l = solver.eigenvalues();
  // Eq. 17 (alpha_1) and Eq. 18 with its literal denominator.
  return internal::FinishPca(w, l(0), l(1), l(2), solver.eigenvectors().col(0), c.trace(),
                             std::sqrt(l(0) * l(0) + l(1) * l(1) + l(2) * l(2)));
}

void RequireMatchingBuckets(const ElevationMap& map, const PointBuckets& buckets) {
  FOOTHOLD_CHECK(buckets.Matches(map),
                 "the point buckets were not built from the cloud of this map ("
                     << buckets.size() << " points in buckets)");
}

}  // namespace

PcaResult ComputeCellPcaReference(const ElevationMap& map, const PointBuckets& buckets,
                                  CellIndex cell, double radius_m) {
  FOOTHOLD_CHECK(map.geometry().Contains(cell),
                 "cell (" << cell.i << "," << cell.j << ") off the map");
  FOOTHOLD_CHECK(std::isfinite(radius_m) && radius_m >= 0.0, "radius " << radius_m);
  FOOTHOLD_CHECK(buckets.geometry().cols == map.cols() && buckets.geometry().rows == map.rows(),
                 "point buckets on another grid");
  ReferenceWorkspace ws;
  return ReferencePca(map, buckets, cell, radius_m, ws);
}

FeatureMap ComputeFeatureMapReference(const ElevationMap& map, const PointBuckets& buckets,
                                      const FeatureOptions& options) {
  options.Validate();
  RequireMatchingBuckets(map, buckets);
  FeatureMap features(map.geometry(), options);
  ReferenceWorkspace ws;
  for (int j = 0; j < map.rows(); ++j) {
    for (int i = 0; i < map.cols(); ++i) {
      for (int k = 0; k < kFeatureRadiusCount; ++k) {
        features.mutable_at({i, j}, k) =
            ReferencePca(map, buckets, {i, j}, options.radii_m[static_cast<std::size_t>(k)], ws);
      }
    }
  }
  return features;
}

}  // namespace foothold
