#include "foothold/planning/feature_vector.h"

#include <gtest/gtest.h>

#include <cmath>

#include "foothold/perception/elevation_map.h"
#include "foothold_testing/test_clouds.h"

namespace foothold {
namespace {

TEST(FeatureVector, NamesInOrder) {
  ASSERT_EQ(kFeatureNames.size(), 11u);
  EXPECT_EQ(kFeatureNames[kCurvature2cm], "curvature_2cm");
  EXPECT_EQ(kFeatureNames[kUphill2cm], "uphill_2cm");
  EXPECT_EQ(kFeatureNames[kCurvature5cm], "curvature_5cm");
  EXPECT_EQ(kFeatureNames[kConcavity5cm], "concavity_5cm");
  EXPECT_EQ(kFeatureNames[kDistance], "distance");
  EXPECT_EQ(kFeatureNames[kLateral], "lateral");
  EXPECT_EQ(kFeatureNames[kForward], "forward");
}

TEST(FeatureVector, PositionFeaturesOfKnownOffsets) {
  const Eigen::Vector2d p_d(1.2, 0.7);
  for (double heading_deg : {0.0, 90.0, 180.0, 270.0, 33.0}) {
    const double h = DegToRad(heading_deg);
    const Eigen::Vector2d d(std::cos(h), std::sin(h));
    const Eigen::Vector2d left(-std::sin(h), std::cos(h));
    for (const auto& [forward, lateral] : {std::pair{0.03, 0.02}, std::pair{-0.05, 0.0},
                                           std::pair{0.0, -0.04}, std::pair{0.1, -0.07}}) {
      const Eigen::Vector2d p_c = p_d + forward * d + lateral * left;
      const PositionFeatures f = ComputePositionFeatures(p_c, p_d, h);
      EXPECT_NEAR(f.forward_m, forward, 1e-12) << heading_deg;
      EXPECT_NEAR(f.lateral_m, lateral, 1e-12) << heading_deg;
      EXPECT_NEAR(f.distance_m, std::hypot(forward, lateral), 1e-12) << heading_deg;
    }
  }
  // Heading 90: walking along +y, a point at +x of p_d is to the right (negative lateral).
  const PositionFeatures f = ComputePositionFeatures({1.25, 0.7}, {1.2, 0.7}, DegToRad(90.0));
  EXPECT_NEAR(f.lateral_m, -0.05, 1e-12);
  EXPECT_NEAR(f.forward_m, 0.0, 1e-12);
}

// A plane rising at 10 degrees along +x, 2x2 points per 1 cm cell, origin (0, 0), 0.6 x 0.4 m.
struct PlaneFixture {
  PlaneFixture() {
    const double t = std::tan(DegToRad(10.0));
    PointCloud cloud =
        test::LatticeCloud([&](double x, double) { return 0.3 + t * x; }, 0.0, 0.0, 60, 40, 0.01);
    MapOptions options;
    options.origin = Eigen::Vector2d(0.0, 0.0);
    map = BuildElevationMap(cloud, options, "plane").map;
    features = ComputeFeatureMapFast(map);
  }
  ElevationMap map;
  FeatureMap features;
};

TEST(FeatureVector, ElevenFeaturesOnAPlane) {
  const PlaneFixture f;
  const CellIndex cell{30, 20};
  const Eigen::Vector2d p_c = f.map.geometry().CellCenter(cell);
  for (double heading_deg : {0.0, 180.0, 33.0}) {
    const double h = DegToRad(heading_deg);
    const Eigen::Vector2d p_d = p_c - 0.03 * Eigen::Vector2d(std::cos(h), std::sin(h));
    const auto xi = ComputeFeatureVector(f.map, f.features, cell, p_d, h);
    ASSERT_TRUE(xi.has_value());
    // The uphill angle along D: the slope seen along D is atan(tan(10 deg) cos(heading)).
    const double seen = RadToDeg(std::atan(std::tan(DegToRad(10.0)) * std::cos(h)));
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR((*xi)(4 * k + 0), 0.0, 1e-12);
      EXPECT_NEAR((*xi)(4 * k + 1), 10.0, 1e-9);
      EXPECT_NEAR((*xi)(4 * k + 2), 90.0, 1e-9);
      EXPECT_NEAR((*xi)(4 * k + 3), 90.0 + seen, 1e-9) << heading_deg;
    }
    EXPECT_NEAR((*xi)(kDistance), 0.03, 1e-12);
    EXPECT_NEAR((*xi)(kLateral), 0.0, 1e-12);
    EXPECT_NEAR((*xi)(kForward), 0.03, 1e-12);
    // On demand gives the same vector.
    const auto again = ComputeFeatureVector(f.map, cell, p_d, h);
    ASSERT_TRUE(again.has_value());
    EXPECT_LE((*again - *xi).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(FeatureVector, InvalidFeaturesAreReported) {
  const PlaneFixture f;
  // Cell (1, 1): the PCA is valid but the f3 circle at 5 cm leaves the map.
  const FeatureEvaluation e = EvaluateFeatures(f.map, f.features, {1, 1}, {0.2, 0.2}, 0.0);
  EXPECT_FALSE(e.complete());
  EXPECT_TRUE(e.valid[kCurvature5cm]);
  EXPECT_FALSE(e.valid[kConcavity5cm]);
  EXPECT_FALSE(e.valid[kConcavity2cm]);  // (1 - 2) < 0: off the map at 2 cm too
  EXPECT_TRUE(std::isnan(e.values(kConcavity5cm)));
  EXPECT_TRUE(e.valid[kDistance]);
  EXPECT_FALSE(ComputeFeatureVector(f.map, f.features, {1, 1}, {0.2, 0.2}, 0.0).has_value());
  // An isolated pair of points: no PCA at either radius, all terrain features invalid.
  PointCloud cloud;
  cloud.points = {{0.0, 0.0, 0.0}, {0.3, 0.3, 0.0}};
  const ElevationMap sparse = BuildElevationMap(cloud, {}, "two points").map;
  const FeatureEvaluation s = EvaluateFeaturesOnDemand(sparse, {0, 0}, {0.1, 0.0}, 0.0);
  for (int k = 0; k < 8; ++k) EXPECT_FALSE(s.valid[static_cast<std::size_t>(k)]) << k;
  EXPECT_EQ(s.terrain[0].pca.status, PcaStatus::kTooFewPoints);
  EXPECT_TRUE(s.valid[kForward]);
  EXPECT_NEAR(s.values(kForward), -0.1 + 0.005, 1e-12);
}

}  // namespace
}  // namespace foothold
