// The filled layer (docs/MAP_FORMAT.md, "Filled layer"): which cells FillHoles fills, the heights
// it gives them, that the measured layer never changes, the file format's version 2, and the
// lattice rule of the default origin.
#include "foothold/perception/hole_filling.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <fstream>
#include <random>
#include <string>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/map_io.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

using ::foothold::testing::ScratchPath;

constexpr double kRes = 0.01;

// A map of cols x rows cells at 1 cm with one point at each cell centre at height z(x, y), except
// where `hole(i, j)` is true; origin (0, 0).
template <typename Height, typename Hole>
ElevationMap LatticeMap(int cols, int rows, Height z, Hole hole) {
  GridGeometry g;
  g.resolution_m = kRes;
  g.cols = cols;
  g.rows = rows;
  ElevationMap map(g, 0.0);
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i) {
      if (hole(i, j)) continue;
      const Eigen::Vector2d c = g.CellCenter({i, j});
      EXPECT_TRUE(map.AddPoint({c.x(), c.y(), z(c.x(), c.y())}));
    }
  }
  return map;
}

double Flat(double, double) {
  return 0.25;
}

TEST(FillHoles, ARoundHoleNarrowerThanTheWidthIsFilledFlatOnFlatGround) {
  // A hole of the cells within 3 cells of (20, 20): 7 cells (7 cm) across.
  const auto hole = [](int i, int j) { return std::hypot(i - 20, j - 20) <= 3.0; };
  ElevationMap map = LatticeMap(40, 40, Flat, hole);
  const std::size_t holes = 40 * 40 - map.valid_cell_count();
  ASSERT_EQ(holes, 29u);  // the cells within 3 cells of (20, 20)
  const HoleFillStats s = FillHoles(map, 0.07);
  EXPECT_EQ(s.filled, holes);
  EXPECT_EQ(s.unknown_left, 0u);
  EXPECT_EQ(map.filled_cell_count(), holes);
  EXPECT_EQ(map.fill_holes_m(), 0.07);
  for (int j = 0; j < 40; ++j) {
    for (int i = 0; i < 40; ++i) {
      if (!hole(i, j)) {
        EXPECT_EQ(map.source({i, j}), CellSource::kMeasured);
        EXPECT_FALSE(map.filled_elevation({i, j}).has_value());
        continue;
      }
      EXPECT_EQ(map.source({i, j}), CellSource::kFilled);
      EXPECT_FALSE(map.valid({i, j}));  // never measured, never points
      EXPECT_EQ(map.point_count({i, j}), 0u);
      EXPECT_FALSE(map.elevation({i, j}).has_value());
      EXPECT_DOUBLE_EQ(*map.filled_elevation({i, j}), 0.25);
      EXPECT_DOUBLE_EQ(*map.ground_elevation({i, j}), 0.25);
    }
  }
}

TEST(FillHoles, AHoleWiderThanTheWidthStaysUnknown) {
  // Round, 17 cells (17 cm) across: the closing with a 10 cm disk leaves every cell of a convex
  // hole wider than the disk unknown.
  const auto hole = [](int i, int j) { return std::hypot(i - 30, j - 30) <= 8.0; };
  ElevationMap map = LatticeMap(60, 60, Flat, hole);
  const std::size_t holes = 60 * 60 - map.valid_cell_count();
  const HoleFillStats s = FillHoles(map, 0.10);
  EXPECT_EQ(s.filled, 0u);
  EXPECT_EQ(s.unknown_left, holes);
  EXPECT_EQ(map.source({30, 30}), CellSource::kUnknown);
  // Wide enough, it is filled.
  EXPECT_EQ(FillHoles(map, 0.18).filled, holes);
}

TEST(FillHoles, AStripIsFilledByItsWidthWhateverItsLength) {
  // A shadow strip of 4 unmeasured columns (4 cm) across the whole map.
  const auto strip = [](int i, int) { return i >= 20 && i < 24; };
  ElevationMap map = LatticeMap(50, 30, Flat, strip);
  EXPECT_EQ(FillHoles(map, 0.03).filled, 0u);  // 4 cm wide > 3 cm
  EXPECT_EQ(FillHoles(map, 0.04).filled, 4u * 30u);
  // Where the strip meets the map's edge, the grid's outside does not erode it.
  EXPECT_EQ(map.source({21, 0}), CellSource::kFilled);
  EXPECT_EQ(map.source({21, 29}), CellSource::kFilled);
}

TEST(FillHoles, HeightsStayWithinTheRimOnASlopeAndTheMeasuredLayerIsUntouched) {
  const auto slope = [](double x, double y) { return 0.1 + 0.3 * x - 0.2 * y; };
  const auto hole = [](int i, int j) { return i >= 10 && i < 14 && j >= 10 && j < 16; };
  ElevationMap map = LatticeMap(30, 30, slope, hole);
  const std::vector<CellMoments> before = map.all_moments();
  FillHoles(map, 0.08);
  ASSERT_EQ(map.filled_cell_count(), 24u);
  double rim_lo = 1e9, rim_hi = -1e9;
  for (int j = 9; j <= 16; ++j) {
    for (int i = 9; i <= 14; ++i) {
      if (hole(i, j)) continue;
      rim_lo = std::min(rim_lo, *map.elevation({i, j}));
      rim_hi = std::max(rim_hi, *map.elevation({i, j}));
    }
  }
  for (int j = 10; j < 16; ++j) {
    for (int i = 10; i < 14; ++i) {
      const double z = *map.filled_elevation({i, j});
      EXPECT_GE(z, rim_lo - 1e-12);
      EXPECT_LE(z, rim_hi + 1e-12);
      // Averaging neighbours on a plane: within a cell's rise of the plane itself.
      const Eigen::Vector2d c = map.geometry().CellCenter({i, j});
      EXPECT_NEAR(z, slope(c.x(), c.y()), 0.3 * 0.03 + 0.2 * 0.03);
    }
  }
  const std::vector<CellMoments>& after = map.all_moments();
  for (std::size_t k = 0; k < after.size(); ++k) {
    EXPECT_EQ(after[k].count, before[k].count);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(after[k].sz),
              std::bit_cast<std::uint64_t>(before[k].sz));
  }
  // A point that lands in a filled cell makes it measured and drops its filled height.
  const Eigen::Vector2d c = map.geometry().CellCenter({11, 12});
  ASSERT_TRUE(map.AddPoint({c.x(), c.y(), 0.5}));
  EXPECT_EQ(map.source({11, 12}), CellSource::kMeasured);
  EXPECT_FALSE(map.filled_elevation({11, 12}).has_value());
  EXPECT_EQ(map.filled_cell_count(), 23u);
}

TEST(FillHoles, ZeroWidthRemovesTheLayerAndBadWidthsAreNamed) {
  ElevationMap map = LatticeMap(20, 20, Flat, [](int i, int j) { return i == 5 && j == 5; });
  FillHoles(map, 0.05);
  EXPECT_EQ(map.filled_cell_count(), 1u);
  FillHoles(map, 0.0);
  EXPECT_TRUE(map.filled_layer().empty());
  EXPECT_EQ(map.fill_holes_m(), 0.0);
  for (const double bad : {-0.1, std::nan(""), HUGE_VAL}) {
    try {
      FillHoles(map, bad);
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("hole-filling width"), std::string::npos) << e.what();
    }
  }
  MapOptions options;
  options.fill_holes_m = -1.0;
  PointCloud cloud;
  cloud.points = {{0, 0, 0}, {0.1, 0.1, 0}, {0.2, 0.0, 0}};
  try {
    BuildElevationMap(cloud, options, "cloud.pcd");
    ADD_FAILURE() << "negative width accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cloud.pcd"), std::string::npos) << e.what();
  }
}

TEST(FillHoles, WhichCellsEqualsABruteForceClosing) {
  // Random maps from 2 % to 60 % unmeasured, so both ways of computing the distances (windows
  // for a few unmeasured cells, the row transform for many) are compared with the definition.
  std::mt19937_64 rng(17);
  for (const double empty : {0.02, 0.1, 0.3, 0.6}) {
    for (const double width : {0.02, 0.05, 0.08}) {
      std::bernoulli_distribution hole(empty);
      std::vector<bool> holes(30 * 24);
      for (auto&& h : holes) h = hole(rng);
      ElevationMap map = LatticeMap(30, 24, Flat, [&](int i, int j) { return holes[j * 30 + i]; });
      FillHoles(map, width);
      const double r2 = std::pow(0.5 * width / kRes, 2) + 1e-9;
      const auto d2 = [](int a, int b) {
        const int di = a % 30 - b % 30, dj = a / 30 - b / 30;
        return static_cast<double>(di * di + dj * dj);
      };
      std::vector<bool> dilated(holes.size());
      for (int a = 0; a < 720; ++a) {
        for (int b = 0; b < 720 && !dilated[a]; ++b) dilated[a] = !holes[b] && d2(a, b) <= r2;
      }
      for (int a = 0; a < 720; ++a) {
        if (!holes[a]) continue;
        bool eroded = false;
        for (int b = 0; b < 720 && !eroded; ++b) eroded = !dilated[b] && d2(a, b) <= r2;
        const bool expected = dilated[a] && !eroded;
        EXPECT_EQ(map.source({a % 30, a / 30}) == CellSource::kFilled, expected)
            << "cell " << a % 30 << "," << a / 30 << " empty " << empty << " width " << width;
      }
    }
  }
}

TEST(MapIoFilled, VersionTwoRoundTripsBitForBitAndIsLaidOutAsDocumented) {
  ElevationMap map = LatticeMap(13, 7, Flat, [](int i, int j) { return i == 6 && j == 3; });
  FillHoles(map, 0.05);
  const std::string path = ScratchPath("filled.map");
  SaveElevationMap(path, map);
  const std::string bytes = ReadWholeFile(path, "test map");
  const std::size_t n = 13 * 7;
  ASSERT_EQ(bytes.size(), 72 + 92 * n);
  const auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (int b = 3; b >= 0; --b) v = (v << 8) | static_cast<unsigned char>(bytes[at + b]);
    return v;
  };
  const auto f64 = [&](std::size_t at) {
    std::uint64_t v = 0;
    for (int b = 7; b >= 0; --b) v = (v << 8) | static_cast<unsigned char>(bytes[at + b]);
    return std::bit_cast<double>(v);
  };
  EXPECT_EQ(u32(12), 2u);
  EXPECT_EQ(f64(64), 0.05);
  const std::size_t hole = 3 * 13 + 6;
  EXPECT_TRUE(std::isnan(f64(72 + 8 * hole)));  // elevation: not measured
  EXPECT_EQ(f64(72 + 8 * n + 8 * hole), 0.25);  // filled height
  EXPECT_TRUE(std::isnan(f64(72 + 8 * n)));     // a measured cell has no filled height
  EXPECT_EQ(u32(72 + 88 * n), 1u);              // count of cell 0
  const ElevationMap loaded = LoadElevationMap(path);
  EXPECT_EQ(loaded.fill_holes_m(), 0.05);
  ASSERT_EQ(loaded.filled_layer().size(), n);
  for (std::size_t k = 0; k < n; ++k) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(loaded.filled_layer()[k]),
              std::bit_cast<std::uint64_t>(map.filled_layer()[k]));
  }
  const std::string again = ScratchPath("filled_again.map");
  SaveElevationMap(again, loaded);
  EXPECT_EQ(ReadWholeFile(again, "test map"), bytes);

  // Corruptions of the version 2 parts, each named.
  const auto put_f64 = [](std::string& b, std::size_t at, double v) {
    const auto u = std::bit_cast<std::uint64_t>(v);
    for (int k = 0; k < 8; ++k) b[at + k] = static_cast<char>(u >> (8 * k));
  };
  struct Case {
    const char* name;
    std::size_t at;
    double value;
    const char* needle;
  };
  for (const Case& c :
       {Case{"NaN width", 64, std::nan(""), "hole-filling width"},
        Case{"zero width", 64, 0.0, "hole-filling width"},
        Case{"filled measured cell", 72 + 8 * n, 0.3, "but is measured"},
        Case{"infinite filled height", 72 + 8 * n + 8 * hole, HUGE_VAL, "filled height of inf"}}) {
    SCOPED_TRACE(c.name);
    std::string bad = bytes;
    put_f64(bad, c.at, c.value);
    const std::string bad_path = ScratchPath("filled_bad.map");
    std::ofstream(bad_path, std::ios::binary).write(bad.data(), static_cast<long>(bad.size()));
    try {
      LoadElevationMap(bad_path);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(bad_path), std::string::npos) << e.what();
    }
  }
  // A version 2 file cut to version 1's length is truncated.
  const std::string cut = ScratchPath("filled_cut.map");
  std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<long>(64 + 84 * n));
  EXPECT_THROW(LoadElevationMap(cut), InputError);
}

TEST(LatticeOrigin, AVoxelisedCloudFillsEveryCellAndEquationSevenLeavesStripes) {
  // Points on a 2 cm lattice stored as float32, as a voxel filter writes them.
  PointCloud cloud;
  for (int j = 0; j < 40; ++j) {
    for (int i = 0; i < 50; ++i) {
      const float x = static_cast<float>(1.37 + 0.02 * i), y = static_cast<float>(-0.55 + 0.02 * j);
      cloud.points.push_back({x, y, 0.4});
    }
  }
  MapOptions options;
  options.resolution_m = 0.02;
  options.fill_holes_m = 0.0;
  const MapBuildResult lattice = BuildElevationMap(cloud, options, "voxels");
  EXPECT_TRUE(lattice.stats.lattice_origin);
  EXPECT_EQ(lattice.map.cols(), 50);
  EXPECT_EQ(lattice.map.rows(), 40);
  EXPECT_EQ(lattice.map.valid_cell_count(), 2000u);  // one point per cell, no empty row
  EXPECT_NEAR(lattice.map.geometry().origin.x(), static_cast<float>(1.37) - 0.01, 1e-12);
  options.origin_rule = OriginRule::kMinimum;  // Eq. 7: the points sit on the cell borders
  const MapBuildResult eq7 = BuildElevationMap(cloud, options, "voxels");
  EXPECT_FALSE(eq7.stats.lattice_origin);
  EXPECT_LT(eq7.map.valid_cell_count(), 2000u);
  // Random points are no lattice.
  PointCloud scan;
  for (int k = 0; k < 2000; ++k) {
    scan.points.push_back({0.013 * k - 17.0 * std::floor(0.013 * k / 17.0), 0.0071 * k, 0.0});
  }
  EXPECT_FALSE(PointsOnGridLattice(scan, std::nullopt, {0.0, 0.0}, 0.02));
  // A few points are never a lattice (two points always lie on some lattice).
  PointCloud two;
  two.points = {{0.0, 0.0, 0.0}, {150.0, 150.0, 0.0}};
  EXPECT_FALSE(PointsOnGridLattice(two, std::nullopt, {0.0, 0.0}, 0.01));
}

}  // namespace
}  // namespace foothold
