#include "foothold/perception/terrain_features.h"

#include <gtest/gtest.h>

#include <cmath>

#include "foothold/perception/cell_disk.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/perception/point_buckets.h"
#include "foothold_testing/test_clouds.h"

namespace foothold {
namespace {

constexpr double kRes = 0.01;
constexpr int kCells = 41;  // query cell (20, 20) sees both disks fully and the f3 circles
constexpr CellIndex kMiddle{20, 20};

// A map of z = height(x, y) on a 2x2 lattice per 1 cm cell, origin (0, 0).
ElevationMap LatticeMap(const std::function<double(double, double)>& height,
                        PointCloud* cloud_out = nullptr) {
  PointCloud cloud = test::LatticeCloud(height, 0.0, 0.0, kCells, kCells, kRes);
  MapOptions options;
  options.origin = Eigen::Vector2d(0.0, 0.0);
  ElevationMap map = BuildElevationMap(cloud, options, "lattice").map;
  EXPECT_EQ(map.cols(), kCells);
  if (cloud_out) *cloud_out = std::move(cloud);
  return map;
}

TEST(TerrainFeatures, TiltedPlaneHasItsSlopeAndUphillAngle) {
  for (double slope_deg : {0.0, 5.0, 20.0, 40.0}) {
    for (double rise_deg : {0.0, 30.0, 90.0, 200.0}) {
      const double t = std::tan(DegToRad(slope_deg));
      const double c = std::cos(DegToRad(rise_deg)), s = std::sin(DegToRad(rise_deg));
      PointCloud cloud;
      const ElevationMap map =
          LatticeMap([&](double x, double y) { return 0.2 + t * (c * x + s * y); }, &cloud);
      const FeatureMap fast = ComputeFeatureMapFast(map);
      const FeatureMap reference =
          ComputeFeatureMapReference(map, PointBuckets(map.geometry(), cloud));
      const std::string label =
          "slope " + std::to_string(slope_deg) + " rising towards " + std::to_string(rise_deg);
      for (int k = 0; k < kFeatureRadiusCount; ++k) {
        for (const FeatureMap* fm : {&fast, &reference}) {
          const PcaResult& pca = fm->at(kMiddle, k);
          ASSERT_TRUE(pca.valid) << label;
          const double r = fm->radius_m(k);
          // Walking up the slope, down it, and across it.
          const auto up = ComputeTerrainFeatures(map, kMiddle, pca, r, DegToRad(rise_deg));
          const auto down = ComputeTerrainFeatures(map, kMiddle, pca, r, DegToRad(rise_deg + 180));
          const auto across = ComputeTerrainFeatures(map, kMiddle, pca, r, DegToRad(rise_deg + 90));
          ASSERT_TRUE(up.curvature && up.slope_deg && up.concavity_deg && up.uphill_deg) << label;
          EXPECT_NEAR(*up.curvature, 0.0, 1e-12) << label;
          EXPECT_NEAR(*up.slope_deg, slope_deg, 1e-9) << label;
          EXPECT_NEAR(*up.concavity_deg, 90.0, 1e-9) << label;  // f3 = 90 on a plane
          EXPECT_NEAR(*up.uphill_deg, 90.0 + slope_deg, 1e-9) << label;
          EXPECT_NEAR(*down.uphill_deg, 90.0 - slope_deg, 1e-9) << label;
          EXPECT_NEAR(*across.uphill_deg, 90.0, 1e-9) << label;
          // No heading, no f4; the other three do not depend on it.
          const auto none = ComputeTerrainFeatures(map, kMiddle, pca, r, std::nullopt);
          EXPECT_FALSE(none.uphill_deg.has_value());
          EXPECT_EQ(none.concavity_deg, up.concavity_deg);
        }
      }
    }
  }
}

// Spherical cap of radius R centred over the middle cell: a pit (bowl) or a bump (dome).
double Sphere(double x, double y, double radius, double sign) {
  const Eigen::Vector2d c(0.205, 0.205);  // centre of cell (20, 20)
  const double rho2 = (Eigen::Vector2d(x, y) - c).squaredNorm();
  return 0.5 + sign * (radius - std::sqrt(radius * radius - rho2));
}

TEST(TerrainFeatures, PitIsConcaveAndBumpIsConvex) {
  constexpr double kR = 0.3;          // larger than the map's half-diagonal (0.29 m)
  for (double sign : {+1.0, -1.0}) {  // +1: pit, -1: bump
    const ElevationMap map = LatticeMap([&](double x, double y) { return Sphere(x, y, kR, sign); });
    const FeatureMap fast = ComputeFeatureMapFast(map);
    for (int k = 0; k < kFeatureRadiusCount; ++k) {
      const double r = fast.radius_m(k);
      const PcaResult& pca = fast.at(kMiddle, k);
      ASSERT_TRUE(pca.valid);
      // By symmetry the normal is vertical and there is no slope, uphill or downhill.
      EXPECT_LE(test::AngleBetween(pca.normal, Eigen::Vector3d::UnitZ()), 1e-9);
      const auto f = ComputeTerrainFeatures(map, kMiddle, pca, r, DegToRad(33.0));
      EXPECT_NEAR(*f.slope_deg, 0.0, 1e-7);
      EXPECT_NEAR(*f.uphill_deg, 90.0, 1e-7);
      // f3 on a sphere: the circle lies h = R - sqrt(R^2 - r^2) above (pit) or below (bump) the
      // centre, so each v_k makes about 90 -+ atan(h / r) with the vertical normal.
      const double h = kR - std::sqrt(kR * kR - r * r);
      const double approx = 90.0 - sign * RadToDeg(std::atan2(h, r));
      EXPECT_NEAR(*f.concavity_deg, approx, 0.5) << "sign " << sign << " r " << r;
      if (sign > 0) {
        EXPECT_LT(*f.concavity_deg, 90.0 - 1.0);
      } else {
        EXPECT_GT(*f.concavity_deg, 90.0 + 1.0);
      }
      // Exactly, for this lattice: sample k sits at the centre of the cell under the circle point
      // at the mean height of that cell's four lattice points (docs/FEATURES.md, "Terrain features"
      // as documented).
      const auto cell_height = [&](int i, int j) {
        double sum = 0.0;
        for (double a : {0.25, 0.75}) {
          for (double b : {0.25, 0.75}) sum += Sphere((i + a) * kRes, (j + b) * kRes, kR, sign);
        }
        return sum / 4.0;
      };
      double exact = 0.0;
      for (int q = 0; q < 8; ++q) {
        const double angle = q * std::numbers::pi / 4.0;
        const int i = static_cast<int>(std::floor((0.205 + r * std::cos(angle)) / kRes + 1e-9));
        const int j = static_cast<int>(std::floor((0.205 + r * std::sin(angle)) / kRes + 1e-9));
        const double rho = std::hypot((i - 20) * kRes, (j - 20) * kRes);
        exact += RadToDeg(std::atan2(rho, cell_height(i, j) - cell_height(20, 20))) / 8.0;
      }
      EXPECT_NEAR(*f.concavity_deg, exact, 1e-9);
      // Curvature: by the symmetry of the lattice about the middle cell, A^T A is diagonal with
      // entries Sxx = Syy and Szz, so Eq. 18 is min / sqrt(min^2 + 2 other^2) of the sums.
      const CellDisk disk(r, kRes);
      std::vector<Eigen::Vector3d> points;
      for (const auto& o : disk.offsets()) {
        for (double a : {0.25, 0.75}) {
          for (double b : {0.25, 0.75}) {
            const double x = (20 + o.di + a) * kRes, y = (20 + o.dj + b) * kRes;
            points.emplace_back(x, y, Sphere(x, y, kR, sign));
          }
        }
      }
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& p : points) mean += p / static_cast<double>(points.size());
      double sxx = 0.0, szz = 0.0;
      for (const auto& p : points) {
        sxx += (p.x() - mean.x()) * (p.x() - mean.x());
        szz += (p.z() - mean.z()) * (p.z() - mean.z());
      }
      ASSERT_LT(szz, sxx);
      EXPECT_NEAR(*f.curvature, szz / std::sqrt(szz * szz + 2 * sxx * sxx), 1e-12) << r;
      // And roughly the continuous value r^2 / (12 sqrt(2) R^2) of a cap over a disk.
      EXPECT_NEAR(*f.curvature, r * r / (12.0 * std::sqrt(2.0) * kR * kR),
                  0.6 * r * r / (12.0 * std::sqrt(2.0) * kR * kR));
    }
  }
}

TEST(TerrainFeatures, ConcavityNeedsEveryHeight) {
  // Remove the points of one cell 2 cm east of the middle: f3 at 2 cm loses a sample.
  PointCloud cloud =
      test::LatticeCloud([](double, double) { return 0.1; }, 0.0, 0.0, kCells, kCells, kRes);
  std::erase_if(cloud.points, [](const Eigen::Vector3d& p) {
    return p.x() > 0.22 && p.x() < 0.23 && p.y() > 0.20 && p.y() < 0.21;
  });
  MapOptions options;
  options.origin = Eigen::Vector2d(0.0, 0.0);
  options.fill_holes_m = 0.0;  // no filled layer: the hole has no height
  const ElevationMap map = BuildElevationMap(cloud, options, "hole").map;
  ASSERT_FALSE(map.valid({22, 20}));
  const FeatureMap fast = ComputeFeatureMapFast(map);
  const auto f2 = ComputeTerrainFeatures(map, kMiddle, fast.at(kMiddle, 0), 0.02, 0.0);
  EXPECT_TRUE(f2.curvature.has_value());
  EXPECT_TRUE(f2.slope_deg.has_value());
  EXPECT_FALSE(f2.concavity_deg.has_value());
  const auto f5 = ComputeTerrainFeatures(map, kMiddle, fast.at(kMiddle, 1), 0.05, 0.0);
  EXPECT_NEAR(*f5.concavity_deg, 90.0, 1e-9);
  // The hole itself has no elevation, so no f3, but its neighbourhood has a normal.
  const auto hole = ComputeTerrainFeatures(map, {22, 20}, fast.at({22, 20}, 0), 0.02, 0.0);
  EXPECT_TRUE(hole.slope_deg.has_value());
  EXPECT_FALSE(hole.concavity_deg.has_value());
  // Near the edge of the map the circle leaves the map.
  const auto edge = ComputeTerrainFeatures(map, {1, 20}, fast.at({1, 20}, 1), 0.05, 0.0);
  EXPECT_TRUE(edge.slope_deg.has_value());
  EXPECT_FALSE(edge.concavity_deg.has_value());
  // An invalid PCA makes all four invalid.
  const auto none = ComputeTerrainFeatures(
      map, kMiddle, internal::InvalidPca(2, PcaStatus::kTooFewPoints), 0.02, 0.0);
  EXPECT_FALSE(none.curvature || none.slope_deg || none.concavity_deg || none.uphill_deg);

  // With the hole filled (the default), f3 takes the filled height there: exactly the plane's.
  options.fill_holes_m = kDefaultFillHolesM;
  const ElevationMap filled = BuildElevationMap(cloud, options, "hole").map;
  ASSERT_EQ(filled.source({22, 20}), CellSource::kFilled);
  EXPECT_FALSE(filled.valid({22, 20}));  // filling never makes a cell measured
  EXPECT_DOUBLE_EQ(*filled.filled_elevation({22, 20}), 0.1);
  const FeatureMap fast_filled = ComputeFeatureMapFast(filled);
  const auto g2 = ComputeTerrainFeatures(filled, kMiddle, fast_filled.at(kMiddle, 0), 0.02, 0.0);
  EXPECT_NEAR(*g2.concavity_deg, 90.0, 1e-9);
  const auto on_hole =
      ComputeTerrainFeatures(filled, {22, 20}, fast_filled.at({22, 20}, 0), 0.02, 0.0);
  EXPECT_NEAR(*on_hole.concavity_deg, 90.0, 1e-9);
  // The map's edge stays: the circle still leaves the map there.
  const auto edge_filled =
      ComputeTerrainFeatures(filled, {1, 20}, fast_filled.at({1, 20}, 1), 0.05, 0.0);
  EXPECT_FALSE(edge_filled.concavity_deg.has_value());
}

TEST(TerrainFeatures, AngleHelpers) {
  EXPECT_NEAR(SlopeDeg({0, 0, 1}), 0.0, 1e-15);
  EXPECT_NEAR(SlopeDeg(Eigen::Vector3d(1, 1, 0).normalized()), 90.0, 1e-12);
  EXPECT_NEAR(SlopeDeg(Eigen::Vector3d(0, -1, 1).normalized()), 45.0, 1e-12);
  // Ground rising along +x has its normal leaning to -x: uphill for heading 0.
  const Eigen::Vector3d n = Eigen::Vector3d(-std::sin(0.3), 0, std::cos(0.3));
  EXPECT_NEAR(*UphillDeg(n, 0.0), 90.0 + RadToDeg(0.3), 1e-12);
  EXPECT_NEAR(*UphillDeg(n, std::numbers::pi), 90.0 - RadToDeg(0.3), 1e-12);
  EXPECT_NEAR(*UphillDeg(n, std::numbers::pi / 2), 90.0, 1e-12);
  // A horizontal normal perpendicular to D has no projection onto the plane (D, z).
  EXPECT_FALSE(UphillDeg({0, 1, 0}, 0.0).has_value());
  EXPECT_NEAR(*UphillDeg({1, 0, 0}, 0.0), 0.0, 1e-12);
}

}  // namespace
}  // namespace foothold
