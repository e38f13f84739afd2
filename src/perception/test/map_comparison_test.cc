// Two elevation maps compared cell by cell (foothold/perception/map_comparison.h).
#include "foothold/perception/map_comparison.h"

#include <gtest/gtest.h>

#include "foothold/base/error.h"

namespace foothold {
namespace {

// A map of `cols` x `rows` 1 cm cells from `origin`, every cell measured at `height` (one point
// at its centre) except those `skip` rejects.
template <typename Skip>
ElevationMap FlatMap(Eigen::Vector2d origin, int cols, int rows, double height, Skip skip) {
  GridGeometry g;
  g.origin = origin;
  g.resolution_m = 0.01;
  g.cols = cols;
  g.rows = rows;
  ElevationMap map(g, 0.0);
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i) {
      if (skip(i, j)) continue;
      const Eigen::Vector2d c = g.CellCenter({i, j});
      map.AddPoint({c.x(), c.y(), height});
    }
  }
  return map;
}

ElevationMap FlatMap(Eigen::Vector2d origin, int cols, int rows, double height) {
  return FlatMap(origin, cols, rows, height, [](int, int) { return false; });
}

// 10 x 10 reference cells; the map is shifted by 5 cells in x (so it has 50 of them), and on
// those its height is 1 cm higher in the left 2 columns and 3 cm higher in the other 3.
TEST(MapComparison, CountsSharedAndAgreeingCellsOnTheSameLattice) {
  const ElevationMap reference = FlatMap({0.0, 0.0}, 10, 10, 0.0);
  GridGeometry g;
  g.origin = {0.05, 0.0};
  g.resolution_m = 0.01;
  g.cols = 10;
  g.rows = 10;
  ElevationMap map(g, 0.0);
  for (int j = 0; j < 10; ++j) {
    for (int i = 0; i < 5; ++i) {
      const Eigen::Vector2d c = g.CellCenter({i, j});
      map.AddPoint({c.x(), c.y(), i < 2 ? 0.01 : 0.03});
    }
  }
  const MapComparison c = CompareElevationMaps(reference, map);
  EXPECT_EQ(c.reference_cells, 100u);
  EXPECT_EQ(c.shared_cells, 50u);
  EXPECT_EQ(c.agreeing_cells, 20u);
  EXPECT_DOUBLE_EQ(c.coverage(), 0.5);
  EXPECT_DOUBLE_EQ(c.agreement(), 0.4);
  EXPECT_NEAR(c.mean_error_m, (20 * 0.01 + 30 * 0.03) / 50.0, 1e-12);
  EXPECT_NEAR(c.rms_error_m, std::sqrt((20 * 1e-4 + 30 * 9e-4) / 50.0), 1e-12);
  EXPECT_NEAR(c.max_abs_error_m, 0.03, 1e-12);

  // The region keeps the reference cells whose centres lie in x [0.07, 0.1]: 3 columns.
  MapComparisonOptions o;
  o.region = Eigen::Vector4d(0.07, 0.1, 0.0, 1.0);
  const MapComparison right = CompareElevationMaps(reference, map, o);
  EXPECT_EQ(right.reference_cells, 30u);
  EXPECT_EQ(right.shared_cells, 30u);
  EXPECT_EQ(right.agreeing_cells, 0u);
  o.tolerance_m = 0.035;
  EXPECT_EQ(CompareElevationMaps(reference, map, o).agreeing_cells, 30u);
}

TEST(MapComparison, UnmeasuredCellsAreNotShared) {
  const ElevationMap reference = FlatMap({0.0, 0.0}, 4, 4, 0.0);
  const ElevationMap holes = FlatMap({0.0, 0.0}, 4, 4, 0.0, [](int i, int) { return i == 0; });
  const MapComparison c = CompareElevationMaps(reference, holes);
  EXPECT_EQ(c.shared_cells, 12u);
  EXPECT_EQ(c.agreeing_cells, 12u);
  EXPECT_EQ(CompareElevationMaps(holes, reference).reference_cells, 12u);
}

TEST(MapComparison, DifferentGridsAndBadOptionsAreErrors) {
  const ElevationMap reference = FlatMap({0.0, 0.0}, 4, 4, 0.0);
  const ElevationMap shifted = FlatMap({0.005, 0.0}, 4, 4, 0.0);
  try {
    CompareElevationMaps(reference, shifted);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "the maps do not share a grid: the reference has 0.01 m cells from origin (0, "
                 "0), the other 0.01 m cells from (0.005, 0); build both with the same "
                 "--resolution and --origin");
  }
  MapComparisonOptions o;
  o.tolerance_m = 0.0;
  EXPECT_THROW(CompareElevationMaps(reference, reference, o), UsageError);
  o.tolerance_m = 0.02;
  o.region = Eigen::Vector4d(1.0, 0.0, 0.0, 1.0);
  EXPECT_THROW(CompareElevationMaps(reference, reference, o), UsageError);
  // Far apart grids share nothing.
  const ElevationMap far = FlatMap({1e6, 0.0}, 4, 4, 0.0);
  EXPECT_EQ(CompareElevationMaps(reference, far).shared_cells, 0u);
}

}  // namespace
}  // namespace foothold
