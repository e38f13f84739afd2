// The coverage of a map's points (docs/MAP_FORMAT.md, "Coverage"): analytic lattices whose
// measured share at every resolution is known exactly, and the suggested resolution.
#include "foothold/perception/map_coverage.h"

#include <gtest/gtest.h>

#include "foothold/base/error.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/hole_filling.h"

namespace foothold {
namespace {

// A 1 m x 1 m map of 1 cm cells (100 x 100, origin 0, 0) with `per_cell` points in every
// `step`-th cell along x and y: a lattice of points `step` cm apart.
ElevationMap Lattice(int step, int per_cell = 1) {
  GridGeometry g;
  g.resolution_m = 0.01;
  g.cols = 100;
  g.rows = 100;
  ElevationMap map(g, 0.0);
  for (int j = 0; j < g.rows; j += step) {
    for (int i = 0; i < g.cols; i += step) {
      const Eigen::Vector2d c = g.CellCenter({i, j});
      for (int k = 0; k < per_cell; ++k) EXPECT_TRUE(map.AddPoint({c.x(), c.y(), 0.1 * k}));
    }
  }
  return map;
}

TEST(MapCoverage, ADenseMapIsFullyMeasured) {
  const CoverageReport r = MeasureCoverage(Lattice(1, 2));
  EXPECT_DOUBLE_EQ(r.block_m, 0.1);
  EXPECT_NEAR(r.ground_m2, 1.0, 1e-12);  // 10 x 10 blocks of 10 cm, every one hit
  EXPECT_EQ(r.at_map.measured_cells, 10000u);
  EXPECT_NEAR(r.at_map.measured_share, 1.0, 1e-12);
  EXPECT_EQ(r.median_points_per_cell, 2u);
  EXPECT_FALSE(r.sparse());
  EXPECT_FALSE(r.suggested.has_value());
  EXPECT_EQ(SparseMapWarning(r, Lattice(1, 2)), "");
}

TEST(MapCoverage, ALatticeThreeCellsApartSuggestsThreeCells) {
  // Points at cells 0, 3, ..., 99: 34 x 34 measured cells of 1 cm over 1 m^2 of ground. At 2 cm
  // each point has a block of its own (4 cm^2 each); at 3 cm every block holds a point.
  const ElevationMap map = Lattice(3);
  const CoverageReport r = MeasureCoverage(map);
  EXPECT_NEAR(r.ground_m2, 1.0, 1e-12);
  EXPECT_EQ(r.at_map.measured_cells, 34u * 34u);
  EXPECT_NEAR(r.at_map.measured_share, 34 * 34 * 1e-4, 1e-12);
  EXPECT_EQ(r.median_points_per_cell, 1u);
  EXPECT_TRUE(r.sparse());
  ASSERT_TRUE(r.suggested.has_value());
  EXPECT_NEAR(r.suggested->resolution_m, 0.03, 1e-15);
  EXPECT_EQ(r.suggested->measured_cells, 34u * 34u);     // ceil(100 / 3) blocks a side
  EXPECT_NEAR(r.suggested->measured_share, 1.0, 1e-12);  // 34 * 3 cm > 1 m: capped at 1
  EXPECT_EQ(SparseMapWarning(r, map),
            "the points are sparse for 0.01 m cells: they measure 11.6 % of the ground they "
            "reach; --resolution 0.03 measures 100.0 %");
}

TEST(MapCoverage, FilledCellsOutnumberingMeasuredOnesAreSaid) {
  ElevationMap map = Lattice(4);  // 25 x 25 points 4 cm apart: every hole 3 cells wide
  FillHoles(map, 0.06);           // a 3 cm radius reaches the lattice's diagonal gaps (2.83 cm)
  ASSERT_GT(map.filled_cell_count(), map.valid_cell_count());
  const CoverageReport r = MeasureCoverage(map);
  EXPECT_NEAR(r.at_map.measured_share, 625 * 1e-4, 1e-12);  // filled cells do not count
  ASSERT_TRUE(r.suggested.has_value());
  EXPECT_NEAR(r.suggested->resolution_m, 0.04, 1e-15);  // 3 cm blocks: 625 of 1156 hit (0.5625)
  EXPECT_NE(SparseMapWarning(r, map).find("and the hole filling gave more cells a height (" +
                                          std::to_string(map.filled_cell_count()) +
                                          ") than the points did (625)"),
            std::string::npos)
      << SparseMapWarning(r, map);
}

TEST(MapCoverage, ACoarseMapIsItsOwnGround) {
  GridGeometry g;
  g.resolution_m = 0.25;  // coarser than a block: a block is one cell
  g.cols = 4;
  g.rows = 2;
  ElevationMap map(g, 0.0);
  EXPECT_THROW(MeasureCoverage(map), InternalError);  // nothing measured
  ASSERT_TRUE(map.AddPoint({0.1, 0.1, 0.0}));
  const CoverageReport r = MeasureCoverage(map);
  EXPECT_DOUBLE_EQ(r.block_m, 0.25);
  EXPECT_NEAR(r.ground_m2, 0.0625, 1e-15);
  EXPECT_NEAR(r.at_map.measured_share, 1.0, 1e-12);
  EXPECT_FALSE(r.sparse());
}

}  // namespace
}  // namespace foothold
