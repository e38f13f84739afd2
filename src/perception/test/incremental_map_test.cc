// Per-frame mapping (foothold/perception/incremental_map.h): after every batch of points the
// incrementally updated features equal ComputeFeatureMapFast of the whole map bit for bit, and
// the cells recomputed are exactly those whose disks hold a touched cell.
#include "foothold/perception/incremental_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <vector>

#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold_testing/feature_bits.h"
#include "foothold_testing/test_clouds.h"

namespace foothold {
namespace {

using test::CellsToRecompute;
using test::CountBitDifferences;

// A random batch over grid g: a dense patch (a tilted plane with noise) at a random place and
// size, plus a few points scattered over the whole grid.
std::vector<Eigen::Vector3d> RandomBatch(const GridGeometry& g, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.003);
  const double w = g.cols * g.resolution_m, h = g.rows * g.resolution_m;
  const double cx = g.origin.x() + w * u(rng), cy = g.origin.y() + h * u(rng);
  const double half = 0.02 + 0.2 * u(rng);
  const double ax = 0.3 * (u(rng) - 0.5), ay = 0.3 * (u(rng) - 0.5), z0 = 0.3 + 0.1 * u(rng);
  const int n = 50 + static_cast<int>(3000 * u(rng));
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < n; ++k) {
    const double x = cx + half * (2 * u(rng) - 1), y = cy + half * (2 * u(rng) - 1);
    out.emplace_back(x, y, z0 + ax * (x - cx) + ay * (y - cy) + noise(rng));
  }
  for (int k = 0; k < 20; ++k) {
    out.emplace_back(g.origin.x() + w * u(rng), g.origin.y() + h * u(rng), 0.3 + noise(rng));
  }
  return out;
}

// The linear indices of the cells of g that the points fall into.
std::set<std::size_t> CellsOf(const GridGeometry& g, const std::vector<Eigen::Vector3d>& points) {
  std::set<std::size_t> out;
  for (const auto& p : points) {
    if (const auto c = g.CellAt(p.head<2>())) out.insert(g.Linear(*c));
  }
  return out;
}

// Adds `batches` random batches to `map`, one UpdateFeatures after each, and checks the counts,
// the recomputed set and the features against the full recomputation after every batch.
void CheckRandomBatches(const ElevationMap& map, const FeatureOptions& options, int batches,
                        std::uint64_t seed) {
  IncrementalMap inc(map, options, 1);
  EXPECT_EQ(CountBitDifferences(inc.features(), ComputeFeatureMapFast(map, options, 2), "start"),
            0u);
  std::mt19937_64 rng(seed);
  for (int b = 0; b < batches; ++b) {
    std::ostringstream label;
    label << "batch " << b;
    const auto points = RandomBatch(map.geometry(), rng);
    const auto touched = CellsOf(map.geometry(), points);
    const AddPointsStats s = inc.AddPoints(points);
    EXPECT_EQ(s.points_in, points.size()) << label.str();
    EXPECT_EQ(s.added + s.off_grid, points.size()) << label.str();
    EXPECT_EQ(s.non_finite, 0u) << label.str();
    EXPECT_EQ(inc.pending_cells(), touched.size()) << label.str();
    EXPECT_EQ(inc.UpdateFeatures(), CellsToRecompute(map.geometry(), options, touched).size())
        << label.str();
    EXPECT_EQ(inc.pending_cells(), 0u) << label.str();
    EXPECT_EQ(CountBitDifferences(inc.features(), ComputeFeatureMapFast(inc.map(), options, 2),
                                  label.str()),
              0u);
  }
}

MapBuildResult RoughMap(double resolution_m, double fill_holes_m = 0.0) {
  MapOptions o;
  o.resolution_m = resolution_m;
  o.origin = Eigen::Vector2d(0.0, 0.0);
  o.fill_holes_m = fill_holes_m;
  return BuildElevationMap(test::RoughCloud(7, 0.0, 0.0, 1.0, 0.8, 20000.0), o, "rough");
}

TEST(IncrementalMap, RandomBatchesEqualTheFullRecomputation) {
  CheckRandomBatches(RoughMap(0.01).map, {}, 8, 1);
}

TEST(IncrementalMap, RandomBatchesOnAnEmptyMap) {
  GridGeometry g;
  g.origin = {-0.5, 0.25};
  g.cols = 70;
  g.rows = 45;
  CheckRandomBatches(ElevationMap(g, 0.2), {}, 6, 2);
}

TEST(IncrementalMap, OtherRadiiAndResolution) {
  // The first radius the larger, 2 cm cells: the union of the disks decides, not index 1.
  FeatureOptions o;
  o.radii_m = {0.06, 0.03};
  CheckRandomBatches(RoughMap(0.02).map, o, 6, 3);
}

TEST(IncrementalMap, GridBorderAndOffGridPointsAreCounted) {
  GridGeometry g;
  g.origin = {1.0, 2.0};
  g.cols = 40;
  g.rows = 30;
  IncrementalMap inc(ElevationMap(g, 0.0), {}, 1);
  // A 3 x 3 lattice (with a slope) inside each corner cell and in a cell on each edge.
  std::vector<Eigen::Vector3d> points;
  const std::vector<CellIndex> border{{0, 0}, {39, 0}, {0, 29}, {39, 29}, {20, 0}, {39, 15}};
  for (const CellIndex c : border) {
    for (int b = 0; b < 3; ++b) {
      for (int a = 0; a < 3; ++a) {
        const double x = 1.0 + (c.i + 0.05 + 0.45 * a) * 0.01;
        const double y = 2.0 + (c.j + 0.05 + 0.45 * b) * 0.01;
        points.emplace_back(x, y, 0.1 + 0.2 * (x - 1.0) + 0.001 * a * b);
      }
    }
  }
  const std::size_t on_grid = points.size();
  // Off the grid: just below the origin and just beyond the last cell, in x and in y.
  points.emplace_back(0.9995, 2.1, 0.0);
  points.emplace_back(1.4005, 2.1, 0.0);
  points.emplace_back(1.2, 1.9995, 0.0);
  points.emplace_back(1.2, 2.3005, 0.0);
  // Not finite or beyond kMaxPointCoordinateM.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  points.emplace_back(nan, 2.1, 0.0);
  points.emplace_back(1.2, 2.1, inf);
  points.emplace_back(1.2, -inf, 0.0);
  points.emplace_back(1.2, 2.1, 2e6);

  const AddPointsStats s = inc.AddPoints(points);
  EXPECT_EQ(s.points_in, points.size());
  EXPECT_EQ(s.added, on_grid);
  EXPECT_EQ(s.off_grid, 4u);
  EXPECT_EQ(s.non_finite, 4u);
  EXPECT_EQ(inc.totals().off_grid, 4u);
  for (const CellIndex c : border) EXPECT_EQ(inc.map().point_count(c), 9u);
  EXPECT_EQ(inc.pending_cells(), border.size());
  std::set<std::size_t> touched;
  for (const CellIndex c : border) touched.insert(g.Linear(c));
  EXPECT_EQ(inc.UpdateFeatures(), CellsToRecompute(g, {}, touched).size());
  EXPECT_TRUE(inc.features().at({0, 0}, 0).valid);
  EXPECT_EQ(inc.features().at({39, 29}, 1).points, 9u);
  EXPECT_EQ(CountBitDifferences(inc.features(), ComputeFeatureMapFast(inc.map(), {}, 1), "border"),
            0u);
}

TEST(IncrementalMap, EmptyBatchIsANoOp) {
  IncrementalMap inc(RoughMap(0.01).map, {}, 1);
  std::mt19937_64 rng(4);
  inc.AddPoints(RandomBatch(inc.map().geometry(), rng));
  EXPECT_GT(inc.UpdateFeatures(), 0u);
  const FeatureMap before = inc.features();
  const std::size_t valid = inc.map().valid_cell_count();

  const AddPointsStats s = inc.AddPoints({});
  EXPECT_EQ(s.points_in, 0u);
  EXPECT_EQ(s.added + s.off_grid + s.non_finite, 0u);
  EXPECT_EQ(inc.pending_cells(), 0u);
  EXPECT_EQ(inc.UpdateFeatures(), 0u);
  EXPECT_EQ(CountBitDifferences(inc.features(), before, "empty batch"), 0u);

  // A batch with no usable point touches nothing either.
  const std::vector<Eigen::Vector3d> unusable{{-5.0, 0.1, 0.3},
                                              {0.1, std::numeric_limits<double>::quiet_NaN(), 0.3}};
  const AddPointsStats t = inc.AddPoints(unusable);
  EXPECT_EQ(t.off_grid, 1u);
  EXPECT_EQ(t.non_finite, 1u);
  EXPECT_EQ(inc.UpdateFeatures(), 0u);
  EXPECT_EQ(inc.map().valid_cell_count(), valid);
  EXPECT_EQ(CountBitDifferences(inc.features(), before, "unusable batch"), 0u);
}

TEST(IncrementalMap, FilledCellsThatGetPointsBecomeMeasured) {
  // A sparse cloud leaves holes that the default width fills.
  MapOptions o;
  o.origin = Eigen::Vector2d(0.0, 0.0);
  const MapBuildResult built =
      BuildElevationMap(test::RoughCloud(9, 0.0, 0.0, 0.6, 0.5, 8000.0), o, "sparse rough");
  ASSERT_GT(built.map.filled_cell_count(), 10u);
  IncrementalMap inc(built.map, {}, 1);
  const GridGeometry& g = inc.map().geometry();
  std::vector<Eigen::Vector3d> points;
  std::size_t filled_touched = 0;
  for (std::size_t k = 0; k < g.cell_count() && filled_touched < 10; ++k) {
    const CellIndex c{static_cast<int>(k % g.cols), static_cast<int>(k / g.cols)};
    if (inc.map().source(c) != CellSource::kFilled) continue;
    points.emplace_back(g.CellCenter(c).x(), g.CellCenter(c).y(), 0.3);
    ++filled_touched;
  }
  ASSERT_EQ(inc.AddPoints(points).added, filled_touched);
  inc.UpdateFeatures();
  EXPECT_EQ(inc.map().filled_cell_count(), built.map.filled_cell_count() - filled_touched);
  for (const auto& p : points) {
    EXPECT_EQ(inc.map().source(*g.CellAt(p.head<2>())), CellSource::kMeasured);
  }
  EXPECT_EQ(CountBitDifferences(inc.features(), ComputeFeatureMapFast(inc.map(), {}, 1), "filled"),
            0u);
}

}  // namespace
}  // namespace foothold
