#include "foothold/perception/feature_map.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "foothold/base/error.h"
#include "foothold/io/point_cloud_io.h"
#include "foothold/perception/cell_disk.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/point_buckets.h"
#include "foothold/terrain/terrain.h"
#include "foothold_testing/test_clouds.h"

namespace foothold {
namespace {

using test::CompareFeatureMaps;

// Builds map, buckets, reference and fast feature maps of `cloud` and compares them.
test::MapComparison CheckFastEqualsReference(const PointCloud& cloud, const MapOptions& options,
                                             const std::string& label,
                                             const FeatureOptions& fo = {}) {
  const MapBuildResult built = BuildElevationMap(cloud, options, label);
  const PointBuckets buckets(built.map.geometry(), cloud, options.crop);
  EXPECT_TRUE(buckets.Matches(built.map)) << label;
  const FeatureMap reference = ComputeFeatureMapReference(built.map, buckets, fo);
  const FeatureMap fast = ComputeFeatureMapFast(built.map, fo, 2);
  return CompareFeatureMaps(fast, reference, 1e-6, 1e-9, label);
}

TEST(CellDisk, CountsOfDesign34) {
  // docs/FEATURES.md, "Validity": 13 cells at r = 2 cm and 81 at r = 5 cm with 1 cm cells.
  EXPECT_EQ(CellDisk(0.02, 0.01).size(), 13u);
  EXPECT_EQ(CellDisk(0.05, 0.01).size(), 81u);
  EXPECT_EQ(CellDisk(0.05, 0.01).reach(), 5);
  EXPECT_EQ(CellDisk(0.05, 0.01).half_width(3), 4);  // (4, 3) lies exactly on the circle
  EXPECT_EQ(CellDisk(0.05, 0.01).half_width(5), 0);
  EXPECT_EQ(CellDisk(0.02, 0.02).size(), 5u);
  EXPECT_EQ(CellDisk(0.05, 0.02).size(), 21u);
  EXPECT_EQ(CellDisk(0.0, 0.01).size(), 1u);
  EXPECT_EQ(CellDisk(0.009, 0.01).size(), 1u);
}

TEST(PointBuckets, SortsPointsLikeTheMap) {
  const PointCloud cloud = test::RoughCloud(5, 0.0, 0.0, 0.3, 0.2);
  const MapBuildResult built = BuildElevationMap(cloud, {}, "rough");
  const PointBuckets buckets(built.map.geometry(), cloud);
  EXPECT_TRUE(buckets.Matches(built.map));
  EXPECT_EQ(buckets.size(), cloud.size());
  EXPECT_EQ(buckets.dropped(), 0u);
  for (int j = 0; j < built.map.rows(); j += 7) {
    for (int i = 0; i < built.map.cols(); i += 5) {
      EXPECT_EQ(buckets.count({i, j}), built.map.point_count({i, j}));
      for (const auto& p : buckets.points({i, j})) {
        EXPECT_EQ(built.map.geometry().CellAt(p.head<2>()), (CellIndex{i, j}));
      }
    }
  }
  // Buckets of another cloud do not match.
  PointCloud other = cloud;
  other.points.pop_back();
  EXPECT_FALSE(PointBuckets(built.map.geometry(), other).Matches(built.map));
}

TEST(FeatureMap, FastEqualsReferenceOnRoughTerrain) {
  const auto cmp = CheckFastEqualsReference(test::RoughCloud(3, 0.0, 0.0, 1.2, 1.0), {},
                                            "rough 1.2x1.0 m at 1 cm");
  EXPECT_GT(cmp.valid, cmp.cells * 9 / 10);
}

TEST(FeatureMap, FastEqualsReferenceOnSparseRoughTerrain) {
  // 0.6 points per cell: many cells have too few points at 2 cm.
  const auto cmp = CheckFastEqualsReference(test::RoughCloud(4, 0.5, -0.2, 0.8, 0.7, 6000.0), {},
                                            "sparse rough at 1 cm");
  EXPECT_LT(cmp.valid, cmp.cells);
  EXPECT_GT(cmp.valid, cmp.cells / 3);
}

TEST(FeatureMap, FastEqualsReferenceOnTheStep) {
  for (double yaw_deg : {0.0, 30.0}) {
    StepSpec spec;
    spec.center_W = {0.6, 0.5};
    spec.yaw_rad = DegToRad(yaw_deg);
    spec.width_m = 3.0;
    spec.extent = {0.0, 1.2, 0.0, 1.0};
    const auto terrain = MakeStepTerrain(spec);
    SampleOptions so;
    so.noise_sigma_m = 0.001;
    so.seed = 21;
    const auto cmp = CheckFastEqualsReference(SampleTerrain(*terrain, so), {},
                                              "step yaw " + std::to_string(yaw_deg));
    EXPECT_EQ(cmp.valid, cmp.cells);
  }
}

TEST(FeatureMap, FastEqualsReferenceAtOtherResolutionsAndRadii) {
  const PointCloud cloud = test::RoughCloud(8, 0.0, 0.0, 0.8, 0.6, 20000.0);
  MapOptions coarse;
  coarse.resolution_m = 0.02;
  CheckFastEqualsReference(cloud, coarse, "rough at 2 cm");
  MapOptions odd;
  odd.resolution_m = 0.013;
  FeatureOptions fo;
  fo.radii_m = {0.0, 0.071};
  CheckFastEqualsReference(cloud, odd, "rough at 1.3 cm, radii 0 and 7.1 cm", fo);
}

TEST(FeatureMap, FarFromTheOriginEqualsAtTheOrigin) {
  const PointCloud cloud = test::RoughCloud(6, 0.0, 0.0, 0.6, 0.5);
  PointCloud far = cloud;
  const Eigen::Vector3d offset(1000.0, -1000.0, 250.0);
  for (auto& p : far.points) p += offset;
  const MapBuildResult a = BuildElevationMap(cloud, {}, "near");
  const MapBuildResult b = BuildElevationMap(far, {}, "far");
  ASSERT_EQ(a.map.cols(), b.map.cols());
  ASSERT_EQ(a.map.rows(), b.map.rows());
  const FeatureMap near_fast = ComputeFeatureMapFast(a.map);
  const FeatureMap far_fast = ComputeFeatureMapFast(b.map);
  CompareFeatureMaps(far_fast, near_fast, 1e-6, 1e-9, "1 km away vs origin (fast)");
  const PointBuckets far_buckets(b.map.geometry(), far);
  CompareFeatureMaps(far_fast, ComputeFeatureMapReference(b.map, far_buckets), 1e-6, 1e-9,
                     "1 km away: fast vs reference");
}

TEST(FeatureMap, ThreadCountDoesNotChangeTheResult) {
  const MapBuildResult built = BuildElevationMap(test::RoughCloud(9, 0.0, 0.0, 0.5, 0.37), {}, "r");
  const FeatureMap one = ComputeFeatureMapFast(built.map, {}, 1);
  for (int threads : {2, 3, 8}) {
    const FeatureMap many = ComputeFeatureMapFast(built.map, {}, threads);
    for (std::size_t c = 0; c < built.map.geometry().cell_count(); ++c) {
      for (int k = 0; k < kFeatureRadiusCount; ++k) {
        const PcaResult& x = one.at_linear(c, k);
        const PcaResult& y = many.at_linear(c, k);
        ASSERT_EQ(x.status, y.status);
        if (!x.valid) continue;
        ASSERT_EQ(x.normal, y.normal) << threads;
        ASSERT_EQ(x.curvature, y.curvature) << threads;
      }
    }
  }
}

TEST(FeatureMap, OnDemandCellsEqualTheMap) {
  const PointCloud cloud = test::RoughCloud(10, 0.0, 0.0, 0.4, 0.4, 15000.0);
  const MapBuildResult built = BuildElevationMap(cloud, {}, "r");
  const PointBuckets buckets(built.map.geometry(), cloud);
  const FeatureMap fast = ComputeFeatureMapFast(built.map);
  const FeatureMap reference = ComputeFeatureMapReference(built.map, buckets);
  for (int j = 0; j < built.map.rows(); j += 3) {
    for (int i = 0; i < built.map.cols(); i += 2) {
      for (int k = 0; k < kFeatureRadiusCount; ++k) {
        const double r = fast.radius_m(k);
        const PcaResult a = ComputeCellPcaFast(built.map, {i, j}, r);
        const PcaResult& b = fast.at({i, j}, k);
        ASSERT_EQ(a.status, b.status);
        ASSERT_EQ(a.points, b.points);
        if (a.valid) {
          EXPECT_LE(test::AngleBetween(a.normal, b.normal), 1e-9);
          EXPECT_NEAR(a.curvature, b.curvature, 1e-12);
        }
        const PcaResult c = ComputeCellPcaReference(built.map, buckets, {i, j}, r);
        const PcaResult& d = reference.at({i, j}, k);
        ASSERT_EQ(c.status, d.status);
        if (c.valid) {
          EXPECT_EQ(c.normal, d.normal);
          EXPECT_EQ(c.curvature, d.curvature);
        }
      }
    }
  }
}

TEST(FeatureMap, InvalidWithFewerThanThreePoints) {
  PointCloud cloud;
  cloud.points = {{0.0, 0.0, 0.1}, {0.015, 0.005, 0.12}, {0.2, 0.2, 0.0}};
  const MapBuildResult built = BuildElevationMap(cloud, {}, "three points");
  const PointBuckets buckets(built.map.geometry(), cloud);
  const FeatureMap fast = ComputeFeatureMapFast(built.map);
  const FeatureMap reference = ComputeFeatureMapReference(built.map, buckets);
  CompareFeatureMaps(fast, reference, 1e-6, 1e-9, "three points");
  EXPECT_EQ(fast.valid_count(0), 0u);
  EXPECT_EQ(fast.valid_count(1), 0u);
  const PcaResult& r = fast.at({0, 0}, 1);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.status, PcaStatus::kTooFewPoints);
  EXPECT_EQ(r.points, 2u);
  EXPECT_TRUE(std::isnan(r.normal.x()));  // no default normal
  EXPECT_TRUE(std::isnan(r.curvature));
}

TEST(FeatureMap, InvalidOnCollinearAndCoincidentPoints) {
  PointCloud cloud;
  // A line through several cells, tilted in z, heights a metre above z_ref (worst rounding).
  for (int k = 0; k < 40; ++k) {
    const double t = 0.003 * k;
    cloud.points.emplace_back(0.1 + t, 0.1 + 0.5 * t, 1.9 + 0.3 * t);
  }
  // Five copies of one point, far from the line.
  for (int k = 0; k < 5; ++k) cloud.points.emplace_back(0.3055, 0.2045, 1.2);
  // The floor below z_ref, so that z_ref = 1 and the line sits near 1.9 m.
  cloud.points.emplace_back(0.35, 0.0, 1.0);
  const MapBuildResult built = BuildElevationMap(cloud, {}, "line");
  const PointBuckets buckets(built.map.geometry(), cloud);
  const FeatureMap fast = ComputeFeatureMapFast(built.map);
  const FeatureMap reference = ComputeFeatureMapReference(built.map, buckets);
  CompareFeatureMaps(fast, reference, 1e-6, 1e-9, "collinear");
  EXPECT_EQ(fast.valid_count(0), 0u);
  EXPECT_EQ(fast.valid_count(1), 0u);
  std::size_t degenerate = 0;
  for (std::size_t c = 0; c < built.map.geometry().cell_count(); ++c) {
    degenerate += fast.at_linear(c, 1).status == PcaStatus::kDegenerate;
  }
  EXPECT_GT(degenerate, 20u);
  const auto spot = built.map.geometry().CellAt({0.3055, 0.2045});
  ASSERT_TRUE(spot);
  EXPECT_EQ(fast.at(*spot, 0).status, PcaStatus::kDegenerate);
  EXPECT_EQ(fast.at(*spot, 0).points, 5u);
}

TEST(FeatureMap, RejectsBadRadius) {
  const MapBuildResult built = BuildElevationMap(test::RoughCloud(1, 0, 0, 0.1, 0.1), {}, "r");
  FeatureOptions fo;
  fo.radii_m = {0.02, -0.05};
  EXPECT_THROW(ComputeFeatureMapFast(built.map, fo), InputError);
  fo.radii_m = {std::nan(""), 0.05};
  EXPECT_THROW(ComputeFeatureMapFast(built.map, fo), InputError);
}

// Real scans (third-party, with their sources and licences in docs/REAL_DATA.md).
std::string DataFile(const std::string& name) {
  return std::string(FOOTHOLD_SHARED_DATA_DIR) + "/plane_seg/" + name;
}

TEST(FeatureMapRealData, AnymalStairsAt2cmAnd1cm) {
  const std::string path = DataFile("anymal_ori_entrance_stair_climb_06.pcd");
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  const PointCloud cloud = ReadPointCloud(path).cloud;
  MapOptions at2;
  at2.resolution_m = 0.02;  // the scan is voxelised on a 2 cm lattice
  const auto a = CheckFastEqualsReference(cloud, at2, "anymal stairs at 2 cm");
  EXPECT_GT(a.valid, a.cells / 3);
  MapOptions at1;
  at1.resolution_m = 0.01;  // at most one point per cell: many invalid cells at 2 cm
  const auto b = CheckFastEqualsReference(cloud, at1, "anymal stairs at 1 cm");
  EXPECT_LT(b.valid, b.cells);
}

TEST(FeatureMapRealData, DrcTerrainAt2cm) {
  MapOptions at2;
  at2.resolution_m = 0.02;
  CheckFastEqualsReference(ReadPointCloud(DataFile("terrain_med.pcd")).cloud, at2,
                           "terrain_med at 2 cm");
}

TEST(FeatureMapRealData, TiltedStepsCroppedAt2cm) {
  MapOptions at2;
  at2.resolution_m = 0.02;
  // The room's walls reach 3.9 m: keep the ground and the blocks (DATA README).
  at2.crop = std::array<double, 6>{-1e9, 1e9, -1e9, 1e9, -1e9, 0.8};
  CheckFastEqualsReference(ReadPointCloud(DataFile("tilted-steps.pcd")).cloud, at2,
                           "tilted-steps at 2 cm");
}

}  // namespace
}  // namespace foothold
