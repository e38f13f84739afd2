// The batched evaluation of xi for many cells (region_features.h) against the one-cell path
// (ComputeFeatureVector with the PCA on demand), and its atan2 against std::atan2.
#include "foothold/planning/region_features.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "foothold/base/error.h"
#include "foothold/perception/atan2.h"
#include "foothold/terrain/terrain.h"
#include "foothold_testing/test_clouds.h"

namespace foothold {
namespace {

// Tolerances of the fast-vs-reference comparison (docs/FEATURES.md): 1e-6 rad for a normal, hence
// for the angles f2, f3, f4 derived from it; 1e-9 for a curvature.
constexpr double kAngleTolDeg = 1e-6 * 180.0 / 3.14159265358979323846;
constexpr double kCurvatureTol = 1e-9;

TEST(RegionAtan2, WithinFourUlpsOfTheLibrary) {
  std::mt19937_64 rng(2019);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> e(-12.0, 12.0);
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k) {
    // Magnitudes over 24 decades, every quadrant, and the octant boundaries.
    double y = g(rng) * std::pow(10.0, e(rng)), x = g(rng) * std::pow(10.0, e(rng));
    if (k % 7 == 0) x = std::abs(y) * (k % 2 ? 1.0 : -1.0);
    if (k % 11 == 0) x = y * 0.41421356237309504880;
    const double r = std::atan2(y, x);
    const double a = internal::Atan2(y, x);
    const double ulps = std::abs(a - r) / (std::numeric_limits<double>::epsilon() * std::abs(r));
    worst = std::max(worst, ulps);
    ASSERT_LE(ulps, 4.0) << "atan2(" << y << ", " << x << ") = " << r << ", got " << a;
  }
  std::cout << "[ atan2    ] worst " << worst << " ulp over 2e5 arguments\n";
  EXPECT_EQ(internal::Atan2(1.0, 0.0), std::atan2(1.0, 0.0));
  EXPECT_EQ(internal::Atan2(-1.0, 0.0), std::atan2(-1.0, 0.0));
  EXPECT_EQ(internal::Atan2(0.0, 1.0), 0.0);
  EXPECT_EQ(internal::Atan2(0.0, -1.0), std::atan2(0.0, -1.0));
  EXPECT_EQ(internal::Atan2(2.0, 2.0), std::atan2(2.0, 2.0));
}

// Every cell of `cells` through the batch and one by one: the same validity, and the values within
// the fast-vs-reference tolerances (the position features exactly). Returns the cells with a
// complete vector.
std::size_t ExpectSameAsOneByOne(const ElevationMap& map, const std::vector<CellIndex>& cells,
                                 const Eigen::Vector2d& p_d, double heading_rad,
                                 const FeatureOptions& options, const std::string& label) {
  RegionFeatureEvaluator evaluator(options);
  std::vector<std::optional<FeatureVector>> xi;
  evaluator.Evaluate(map, cells, p_d, heading_rad, &xi);
  EXPECT_EQ(xi.size(), cells.size());
  std::size_t complete = 0;
  double worst_angle = 0.0, worst_curvature = 0.0;
  for (std::size_t n = 0; n < cells.size(); ++n) {
    const auto one = ComputeFeatureVector(map, cells[n], p_d, heading_rad, options);
    const std::string where =
        label + " cell (" + std::to_string(cells[n].i) + "," + std::to_string(cells[n].j) + ")";
    EXPECT_EQ(xi[n].has_value(), one.has_value()) << where;
    for (int k = 0; k < kFeatureRadiusCount; ++k) {
      const PcaResult p = ComputeCellPcaFast(map, cells[n], options.radii_m[k]);
      EXPECT_EQ(evaluator.pca(n, k).status, p.status) << where;
      EXPECT_EQ(evaluator.pca(n, k).points, p.points) << where;
    }
    if (!xi[n] || !one) continue;
    ++complete;
    for (int f : {kCurvature2cm, kCurvature5cm}) {
      EXPECT_NEAR((*xi[n])[f], (*one)[f], kCurvatureTol) << where << " " << kFeatureNames[f];
      worst_curvature = std::max(worst_curvature, std::abs((*xi[n])[f] - (*one)[f]));
    }
    for (int f : {kSlope2cm, kConcavity2cm, kUphill2cm, kSlope5cm, kConcavity5cm, kUphill5cm}) {
      EXPECT_NEAR((*xi[n])[f], (*one)[f], kAngleTolDeg) << where << " " << kFeatureNames[f];
      worst_angle = std::max(worst_angle, std::abs((*xi[n])[f] - (*one)[f]));
    }
    for (int f : {kDistance, kLateral, kForward}) {
      EXPECT_EQ((*xi[n])[f], (*one)[f]) << where << " " << kFeatureNames[f];
    }
  }
  std::cout << "[ region   ] " << label << ": " << cells.size() << " cells, " << complete
            << " complete, max angle difference " << worst_angle << " deg, curvature "
            << worst_curvature << "\n";
  return complete;
}

std::vector<CellIndex> Box(int i0, int j0, int i1, int j1) {
  std::vector<CellIndex> cells;
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) cells.push_back({i, j});
  }
  return cells;
}

// Rough ground sampled on a lattice (2 x 2 points in every 1 cm cell), so that every feature of
// a cell is valid unless its neighbourhood leaves the map.
ElevationMap LatticeRoughMap() {
  const auto height = [](double x, double y) {
    return 0.3 + 0.02 * std::sin(23.0 * x) * std::cos(17.0 * y) +
           0.01 * std::sin(61.0 * x + 5.0 * y);
  };
  MapOptions options;
  options.origin = Eigen::Vector2d(0.0, 0.0);
  return BuildElevationMap(test::LatticeCloud(height, 0.0, 0.0, 50, 40, 0.01), options, "lattice")
      .map;
}

TEST(RegionFeatures, EqualOneByOneOnRoughTerrain) {
  const ElevationMap lattice = LatticeRoughMap();
  for (double heading_deg : {0.0, 30.0, 137.0}) {
    const std::size_t complete =
        ExpectSameAsOneByOne(lattice, Box(10, 12, 40, 28), {0.25, 0.2}, DegToRad(heading_deg), {},
                             "lattice, heading " + std::to_string(heading_deg));
    EXPECT_EQ(complete, 31u * 17u);
  }
  // Random points, 4 per cell on average: cells without points make some vectors incomplete.
  const ElevationMap map =
      BuildElevationMap(test::RoughCloud(3, 0.0, 0.0, 0.6, 0.5), {}, "rough").map;
  const std::size_t complete =
      ExpectSameAsOneByOne(map, Box(10, 12, 40, 38), {0.25, 0.25}, 0.7, {}, "rough");
  EXPECT_GT(complete, 31u * 27u / 2);
}

TEST(RegionFeatures, EqualOneByOneAtTheMapEdgesAndOnSparseGround) {
  // 2 points per cell on average: many cells without enough points or without an elevation.
  const PointCloud cloud = test::RoughCloud(5, 0.0, 0.0, 0.5, 0.4, 20000.0);
  MapOptions unfilled;
  unfilled.fill_holes_m = 0.0;
  const ElevationMap sparse = BuildElevationMap(cloud, unfilled, "sparse").map;
  const std::size_t complete = ExpectSameAsOneByOne(
      sparse, Box(0, 0, sparse.cols() - 1, sparse.rows() - 1), {0.2, 0.2}, 0.4, {}, "sparse");
  EXPECT_GT(complete, 0u);
  EXPECT_LT(complete, static_cast<std::size_t>(sparse.cols() * sparse.rows()) / 2);
  // The same ground with its holes filled: f3 takes the filled heights, in both paths alike, and
  // more vectors are complete.
  const ElevationMap filled = BuildElevationMap(cloud, {}, "sparse, filled").map;
  ASSERT_GT(filled.filled_cell_count(), 0u);
  const std::size_t complete_filled =
      ExpectSameAsOneByOne(filled, Box(0, 0, filled.cols() - 1, filled.rows() - 1), {0.2, 0.2}, 0.4,
                           {}, "sparse, filled");
  EXPECT_GT(complete_filled, complete);
  // Every cell of the lattice map: within 5 cells of an edge the 5 cm circle of f3 leaves the map.
  const ElevationMap lattice = LatticeRoughMap();
  const std::size_t edge = ExpectSameAsOneByOne(
      lattice, Box(0, 0, lattice.cols() - 1, lattice.rows() - 1), {0.1, 0.1}, -2.0, {}, "edges");
  EXPECT_EQ(edge, static_cast<std::size_t>((lattice.cols() - 10) * (lattice.rows() - 10)));
}

TEST(RegionFeatures, EqualOneByOneAcrossAStep) {
  // Section 6.2's step, yawed: at its edges the circle points of f3 are far from 90 deg from n,
  // where the batch falls back to one angle per point.
  StepSpec spec;
  spec.center_W = {0.4, 0.3};
  spec.yaw_rad = DegToRad(30.0);
  spec.extent = {0.0, 0.8, 0.0, 0.6};
  SampleOptions so;
  so.noise_sigma_m = 0.001;
  so.seed = 11;
  const ElevationMap map =
      BuildElevationMap(SampleTerrain(*MakeStepTerrain(spec), so), {}, "step").map;
  ExpectSameAsOneByOne(map, Box(15, 10, 65, 50), {0.4, 0.3}, DegToRad(30.0), {}, "step");
}

TEST(RegionFeatures, AnyOrderRepeatsAndLooseSpans) {
  const ElevationMap map =
      BuildElevationMap(test::RoughCloud(8, 0.0, 0.0, 0.5, 0.5), {}, "rough").map;
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> ci(0, map.cols() - 1), cj(0, map.rows() - 1);
  std::vector<CellIndex> cells;
  for (int k = 0; k < 300; ++k) cells.push_back({ci(rng), cj(rng)});
  cells.push_back(cells[3]);  // a repeat
  ExpectSameAsOneByOne(map, cells, {0.2, 0.3}, 1.1, {}, "scattered");
  // A diagonal line, as the selection's line mode gives.
  std::vector<CellIndex> line;
  for (int k = 0; k < 25; ++k) line.push_back({8 + k, 30 - k / 2});
  ExpectSameAsOneByOne(map, line, {0.2, 0.3}, -0.46, {}, "line");
}

TEST(RegionFeatures, OtherRadiiAndCircleOffsetsOnACellBoundary) {
  const ElevationMap map =
      BuildElevationMap(test::RoughCloud(9, 0.0, 0.0, 0.5, 0.5), {}, "rough").map;
  FeatureOptions options;
  options.radii_m = {0.0, 0.071};
  // Radius 0: the circle of f3 stays in the cell itself, so no vector is complete.
  EXPECT_EQ(
      ExpectSameAsOneByOne(map, Box(10, 10, 38, 38), {0.25, 0.25}, 0.3, options, "0 and 7.1 cm"),
      0u);
  // 0.5 + r / res + 1e-9 = 3 exactly: the circle point at 0 deg lies on a cell boundary, where
  // the batch looks the cell up per cell, as ConcavityDeg does.
  options.radii_m = {(2.5 - 1e-9) * 0.01, 0.05};
  ExpectSameAsOneByOne(map, Box(10, 10, 38, 38), {0.25, 0.25}, 0.3, options, "on a boundary");
}

TEST(RegionFeatures, PcaIsTheWholeMapsBitForBit) {
  // The same row-span engine: a cell's PCA does not depend on the span it was computed in.
  const ElevationMap map =
      BuildElevationMap(test::RoughCloud(4, 0.0, 0.0, 0.5, 0.4), {}, "rough").map;
  const FeatureMap whole = ComputeFeatureMapFast(map, {}, 1);
  const std::vector<CellIndex> cells = Box(7, 9, 33, 29);
  RegionFeatureEvaluator evaluator;
  std::vector<std::optional<FeatureVector>> xi;
  evaluator.Evaluate(map, cells, {0.2, 0.2}, 0.0, &xi);
  for (std::size_t n = 0; n < cells.size(); ++n) {
    for (int k = 0; k < kFeatureRadiusCount; ++k) {
      const PcaResult& a = evaluator.pca(n, k);
      const PcaResult& b = whole.at(cells[n], k);
      ASSERT_EQ(a.status, b.status);
      if (!a.valid) continue;
      EXPECT_EQ(a.normal, b.normal);
      EXPECT_EQ(a.curvature, b.curvature);
    }
  }
}

TEST(RegionFeatures, ChecksItsInput) {
  FeatureOptions bad;
  bad.radii_m = {0.02, -0.05};
  EXPECT_THROW(RegionFeatureEvaluator{bad}, InputError);
  const ElevationMap map =
      BuildElevationMap(test::RoughCloud(1, 0.0, 0.0, 0.2, 0.2), {}, "rough").map;
  RegionFeatureEvaluator evaluator;
  std::vector<std::optional<FeatureVector>> xi;
  EXPECT_THROW(evaluator.Evaluate(map, {{-1, 3}}, {0.1, 0.1}, 0.0, &xi), InternalError);
  evaluator.Evaluate(map, {}, {0.1, 0.1}, 0.0, &xi);
  EXPECT_TRUE(xi.empty());
  EXPECT_EQ(ComputeFeatureVectors(map, {{5, 5}}, {0.1, 0.1}, 0.0).size(), 1u);
}

}  // namespace
}  // namespace foothold
