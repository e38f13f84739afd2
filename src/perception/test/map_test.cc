#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/io/point_cloud_io.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/map_io.h"
#include "foothold/terrain/terrain.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

namespace fs = std::filesystem;

using ::foothold::testing::ScratchDir;
using ::foothold::testing::ScratchPath;

// The number of entries in the folder `dir`.
std::size_t EntryCount(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), {}));
}

std::string ReadBytes(const std::string& path) {
  return ReadWholeFile(path, "test file");
}
void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}
template <typename T>
T GetLE(const std::string& bytes, std::size_t offset) {
  std::uint64_t v = 0;
  for (std::size_t b = 0; b < sizeof(T); ++b) {
    v |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[offset + b])) << (8 * b);
  }
  if constexpr (sizeof(T) == 4) {
    return std::bit_cast<T>(static_cast<std::uint32_t>(v));
  } else {
    return std::bit_cast<T>(v);
  }
}
template <typename T>
void PutLE(std::string& bytes, std::size_t offset, T value) {
  std::uint64_t v = 0;
  if constexpr (sizeof(T) == 4) {
    v = std::bit_cast<std::uint32_t>(value);
  } else {
    v = std::bit_cast<std::uint64_t>(value);
  }
  for (std::size_t b = 0; b < sizeof(T); ++b) bytes[offset + b] = static_cast<char>(v >> (8 * b));
}

// Expects `f` to throw InputError whose message contains `needle`.
template <typename F>
void ExpectInputError(F&& f, const std::string& needle, const std::string& why) {
  try {
    f();
    ADD_FAILURE() << why << ": no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << why << ": message '" << e.what() << "' does not contain '" << needle << "'";
  }
}

// A map with valid and invalid cells, noise and a step: everything the format must carry.
// A step map with a hole; without a filled layer (format version 1) unless `fill_holes_m` > 0.
MapBuildResult StepMap(double resolution_m = 0.01, double fill_holes_m = 0.0) {
  SampleOptions o;
  o.density_per_m2 = 20000.0;
  o.noise_sigma_m = 0.002;
  o.seed = 4;
  StepSpec spec;
  spec.extent = {0.0, 1.2, 0.0, 0.9};
  spec.center_W = {0.6, 0.45};
  spec.yaw_rad = 0.3;
  spec.width_m = 0.5;
  PointCloud cloud = SampleTerrain(*MakeStepTerrain(spec), o);
  // A hole, so some cells are invalid.
  std::erase_if(cloud.points, [](const Eigen::Vector3d& p) {
    return (p.head<2>() - Eigen::Vector2d(0.3, 0.3)).norm() < 0.1;
  });
  MapOptions mo;
  mo.resolution_m = resolution_m;
  mo.fill_holes_m = fill_holes_m;
  return BuildElevationMap(cloud, mo, "step cloud");
}

void ExpectSameMap(const ElevationMap& a, const ElevationMap& b) {
  EXPECT_EQ(a.cols(), b.cols());
  EXPECT_EQ(a.rows(), b.rows());
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.geometry().origin.x()),
            std::bit_cast<std::uint64_t>(b.geometry().origin.x()));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.geometry().origin.y()),
            std::bit_cast<std::uint64_t>(b.geometry().origin.y()));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.resolution_m()),
            std::bit_cast<std::uint64_t>(b.resolution_m()));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.z_ref()), std::bit_cast<std::uint64_t>(b.z_ref()));
  ASSERT_EQ(a.all_moments().size(), b.all_moments().size());
  // Both vectors were value-initialised (padding zeroed), so the whole arrays compare bytewise.
  EXPECT_EQ(std::memcmp(a.all_moments().data(), b.all_moments().data(),
                        a.all_moments().size() * sizeof(CellMoments)),
            0);
  for (std::size_t k = 0; k < a.all_moments().size(); ++k) {
    const CellMoments& m = a.all_moments()[k];
    const CellMoments& n = b.all_moments()[k];
    ASSERT_EQ(m.count, n.count) << k;
    const double ma[] = {m.sx, m.sy, m.sz, m.sxx, m.sxy, m.sxz, m.syy, m.syz, m.szz};
    const double na[] = {n.sx, n.sy, n.sz, n.sxx, n.sxy, n.sxz, n.syy, n.syz, n.szz};
    ASSERT_EQ(std::memcmp(ma, na, sizeof(ma)), 0) << "cell " << k;
  }
}

// ---------------------------------------------------------------------------------------------
// Map file format

TEST(MapIo, RoundTripIsExact) {
  const MapBuildResult built = StepMap();
  const ElevationMap& map = built.map;
  ASSERT_GT(map.valid_cell_count(), 0u);
  ASSERT_LT(map.valid_cell_count(), map.geometry().cell_count());
  const std::string path = ScratchPath("round_trip_step.map");
  SaveElevationMap(path, map);
  const ElevationMap loaded = LoadElevationMap(path);
  ExpectSameMap(map, loaded);
  // Saving the loaded map gives the same bytes.
  const std::string again = ScratchPath("round_trip_again.map");
  SaveElevationMap(again, loaded);
  EXPECT_EQ(ReadBytes(path), ReadBytes(again));
  // A map far from the world origin with a negative z_ref and an odd cell count.
  TerrainBox box{{1000.31, -2000.2}, 0.2, 0.1, 0.05, 0.7};
  const auto far = MakeBoxTerrain({box}, {1000.0, 1000.57, -2000.5, -1999.93}, -3.5);
  PointCloud cloud = SampleTerrain(*far, {9000.0, 0.001, 9, true});
  MapOptions mo;
  mo.resolution_m = 0.03;
  const ElevationMap far_map = BuildElevationMap(cloud, mo).map;
  EXPECT_EQ(far_map.z_ref(), -4.0);
  SaveElevationMap(path, far_map);  // replaces the first file
  ExpectSameMap(far_map, LoadElevationMap(path));
}

TEST(MapIo, LayoutIsAsDocumented) {
  const ElevationMap map = StepMap(0.02).map;
  const std::string path = ScratchPath("layout.map");
  SaveElevationMap(path, map);
  const std::string bytes = ReadBytes(path);
  const std::size_t n = map.geometry().cell_count();
  ASSERT_EQ(bytes.size(), 64 + 84 * n);
  EXPECT_EQ(bytes.substr(0, 12), std::string("FOOTHOLDMAP\0", 12));
  EXPECT_EQ(GetLE<std::uint32_t>(bytes, 12), 1u);
  EXPECT_EQ(GetLE<std::uint32_t>(bytes, 16), static_cast<std::uint32_t>(map.cols()));
  EXPECT_EQ(GetLE<std::uint32_t>(bytes, 20), static_cast<std::uint32_t>(map.rows()));
  EXPECT_EQ(GetLE<double>(bytes, 24), map.geometry().origin.x());
  EXPECT_EQ(GetLE<double>(bytes, 32), map.geometry().origin.y());
  EXPECT_EQ(GetLE<double>(bytes, 40), map.resolution_m());
  EXPECT_EQ(GetLE<double>(bytes, 48), map.z_ref());
  EXPECT_EQ(GetLE<std::uint64_t>(bytes, 56), n);
  for (int j = 0; j < map.rows(); ++j) {
    for (int i = 0; i < map.cols(); ++i) {
      const CellIndex c{i, j};
      const std::size_t k = static_cast<std::size_t>(j) * map.cols() + i;  // row-major, x fastest
      const double z = GetLE<double>(bytes, 64 + 8 * k);
      const auto elevation = map.elevation(c);
      if (elevation) {
        EXPECT_EQ(z, *elevation);
      } else {
        EXPECT_TRUE(std::isnan(z));
      }
      const CellMoments& m = map.moments(c);
      const std::size_t mo = 64 + 8 * n + 72 * k;
      EXPECT_EQ(GetLE<double>(bytes, mo + 0), m.sx);
      EXPECT_EQ(GetLE<double>(bytes, mo + 16), m.sz);
      EXPECT_EQ(GetLE<double>(bytes, mo + 32), m.sxy);
      EXPECT_EQ(GetLE<double>(bytes, mo + 64), m.szz);
      EXPECT_EQ(GetLE<std::uint32_t>(bytes, 64 + 80 * n + 4 * k), m.count);
    }
  }
}

TEST(MapIo, EveryCorruptionIsRejectedNamingTheFile) {
  const ElevationMap map = StepMap(0.02).map;
  const std::string good_path = ScratchPath("corruption_good.map");
  SaveElevationMap(good_path, map);
  const std::string good = ReadBytes(good_path);
  const std::size_t n = map.geometry().cell_count();
  // Find a valid and an invalid cell.
  std::size_t valid = n, invalid = n;
  for (std::size_t k = 0; k < n; ++k) {
    if (map.all_moments()[k].count > 1 && valid == n) valid = k;
    if (map.all_moments()[k].count == 0 && invalid == n) invalid = k;
  }
  ASSERT_LT(valid, n);
  ASSERT_LT(invalid, n);
  const std::size_t elevations = 64, moments = 64 + 8 * n, counts = 64 + 80 * n;

  struct Case {
    std::string name;
    std::string bytes;
    std::string needle;
  };
  std::vector<Case> cases;
  auto with = [&](const std::string& name, const std::string& needle, auto edit) {
    std::string b = good;
    edit(b);
    cases.push_back({name, b, needle});
  };
  cases.push_back({"empty", "", "empty"});
  {
    std::mt19937_64 rng(12);
    std::string random(good.size(), '\0');
    for (auto& ch : random) ch = static_cast<char>(rng() & 0xFF);
    cases.push_back({"random bytes", random, "magic"});
  }
  cases.push_back({"text", "# .PCD v0.7\nVERSION 0.7\n", "magic"});
  cases.push_back({"magic only", good.substr(0, 12), "truncated"});
  cases.push_back({"half header", good.substr(0, 40), "truncated"});
  cases.push_back({"header only", good.substr(0, 64), "truncated"});
  cases.push_back({"last byte missing", good.substr(0, good.size() - 1), "truncated"});
  cases.push_back({"half the cells", good.substr(0, 64 + 42 * n), "truncated"});
  cases.push_back({"trailing byte", good + '\0', "trailing"});
  with("bad magic", "magic", [](std::string& b) { b[3] = 'X'; });
  with("version 3", "version 3", [](std::string& b) { PutLE<std::uint32_t>(b, 12, 3); });
  with("zero columns", "grid size", [](std::string& b) { PutLE<std::uint32_t>(b, 16, 0); });
  with("cell count mismatch", "cell count",
       [&](std::string& b) { PutLE<std::uint64_t>(b, 56, n + 1); });
  with("more columns", "truncated", [&](std::string& b) {
    PutLE<std::uint32_t>(b, 16, static_cast<std::uint32_t>(map.cols() + 1));
    PutLE<std::uint64_t>(b, 56, n + static_cast<std::uint64_t>(map.rows()));
  });
  with("huge grid", "more than the limit of 24403223 cells (4294967296 bytes", [](std::string& b) {
    PutLE<std::uint32_t>(b, 16, 100000);
    PutLE<std::uint32_t>(b, 20, 100000);
    PutLE<std::uint64_t>(b, 56, 10000000000ull);
  });
  with("NaN origin", "origin", [](std::string& b) { PutLE<double>(b, 24, NAN); });
  with("infinite origin", "origin", [](std::string& b) { PutLE<double>(b, 32, INFINITY); });
  with("zero resolution", "resolution", [](std::string& b) { PutLE<double>(b, 40, 0.0); });
  with("negative resolution", "resolution", [](std::string& b) { PutLE<double>(b, 40, -0.02); });
  with("NaN z_ref", "z_ref", [](std::string& b) { PutLE<double>(b, 48, NAN); });
  with("changed z_ref", "elevation", [](std::string& b) { PutLE<double>(b, 48, 1.0); });
  with("NaN moment", "non-finite moment",
       [&](std::string& b) { PutLE<double>(b, moments + 72 * valid + 8 * 5, NAN); });
  with("moment in an empty cell", "no points",
       [&](std::string& b) { PutLE<double>(b, moments + 72 * invalid + 8 * 8, 1e-4); });
  with("elevation in an empty cell", "no points",
       [&](std::string& b) { PutLE<double>(b, elevations + 8 * invalid, 0.05); });
  with("count of an empty cell", "elevation",
       [&](std::string& b) { PutLE<std::uint32_t>(b, counts + 4 * invalid, 3); });
  with("count changed", "elevation", [&](std::string& b) {
    PutLE<std::uint32_t>(b, counts + 4 * valid, map.all_moments()[valid].count + 1);
  });
  with("count zeroed", "no points",
       [&](std::string& b) { PutLE<std::uint32_t>(b, counts + 4 * valid, 0); });
  with("elevation changed", "elevation", [&](std::string& b) {
    PutLE<double>(b, elevations + 8 * valid, GetLE<double>(b, elevations + 8 * valid) + 1e-12);
  });
  with("x beyond the cell", "inside the cell", [&](std::string& b) {
    PutLE<double>(b, moments + 72 * valid, 0.02 * map.all_moments()[valid].count);
  });
  with("negative square", "inside the cell",
       [&](std::string& b) { PutLE<double>(b, moments + 72 * valid + 8 * 3, -1e-6); });

  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = ScratchPath("corruption_bad.map");
    WriteBytes(path, c.bytes);
    ExpectInputError([&] { LoadElevationMap(path); }, "'" + path + "'", c.name);
    ExpectInputError([&] { LoadElevationMap(path); }, c.needle, c.name);
  }
  ExpectInputError([&] { LoadElevationMap(ScratchPath("missing.map")); }, "does not exist",
                   "missing");
  ExpectInputError([&] { LoadElevationMap(ScratchPath("")); }, "directory", "directory");
  // The good file still loads.
  ExpectSameMap(map, LoadElevationMap(good_path));
}

TEST(MapIo, SaveRefusesBadMapsAndLeavesNoFile) {
  // An empty folder of its own, so that any file left behind shows.
  const fs::path dir = ScratchDir() / "save_refuses";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "out.map").string();
  ExpectInputError([&] { SaveElevationMap(path, ElevationMap()); }, "no cells", "empty map");
  ElevationMap bad = StepMap(0.05).map;
  for (auto& m : bad.mutable_moments()) {
    if (m.count > 0) {
      m.sz = NAN;
      break;
    }
  }
  ExpectInputError([&] { SaveElevationMap(path, bad); }, path, "NaN moment");
  EXPECT_EQ(EntryCount(dir), 0u);
  ExpectInputError(
      [&] { SaveElevationMap((dir / "no/such/folder/x.map").string(), StepMap(0.05).map); },
      "no/such/folder", "missing folder");
  ExpectInputError([&] { SaveElevationMap((dir / "").string(), StepMap(0.05).map); }, "directory",
                   "directory");
  EXPECT_EQ(EntryCount(dir), 0u);
}

// ---------------------------------------------------------------------------------------------
// BuildElevationMap (Section 3.1)

// Slow reference: bucket points by docs/MAP_FORMAT.md, "The grid" and average z per cell (Eq. 8,
// 10).
struct RefCell {
  std::size_t count{0};
  double sum_z{0.0};
};
std::map<std::pair<int, int>, RefCell> ReferenceCells(const PointCloud& cloud, Eigen::Vector2d o,
                                                      double res) {
  std::map<std::pair<int, int>, RefCell> cells;
  for (const auto& p : cloud.points) {
    const int i = static_cast<int>(std::floor((p.x() - o.x()) / res + 1e-9));
    const int j = static_cast<int>(std::floor((p.y() - o.y()) / res + 1e-9));
    RefCell& c = cells[{i, j}];
    ++c.count;
    c.sum_z += p.z();
  }
  return cells;
}

void ExpectMatchesReference(const ElevationMap& map, const PointCloud& cloud) {
  const auto ref = ReferenceCells(cloud, map.geometry().origin, map.resolution_m());
  std::size_t valid = 0;
  for (int j = 0; j < map.rows(); ++j) {
    for (int i = 0; i < map.cols(); ++i) {
      const auto it = ref.find({i, j});
      const CellIndex c{i, j};
      if (it == ref.end()) {
        EXPECT_FALSE(map.valid(c));  // Eq. 11
        EXPECT_FALSE(map.elevation(c).has_value());
        continue;
      }
      ++valid;
      ASSERT_TRUE(map.valid(c));
      EXPECT_EQ(map.point_count(c), it->second.count);
      EXPECT_NEAR(*map.elevation(c), it->second.sum_z / it->second.count, 1e-12);  // Eq. 10
    }
  }
  EXPECT_EQ(valid, ref.size());
  EXPECT_EQ(map.valid_cell_count(), ref.size());
}

TEST(BuildElevationMap, OriginAtTheMinimumAndMeanElevation) {
  const auto rough = MakeRoughTerrain(3, 0.04, {-0.37, 1.1, 0.25, 1.3});
  SampleOptions o;
  o.density_per_m2 = 30000.0;
  o.noise_sigma_m = 0.003;
  const PointCloud cloud = SampleTerrain(*rough, o);
  MapOptions mo;
  const MapBuildResult r = BuildElevationMap(cloud, mo);
  const CloudBounds b = ComputeBounds(cloud);
  EXPECT_EQ(r.map.geometry().origin, Eigen::Vector2d(b.min.x(), b.min.y()));  // Eq. 7
  EXPECT_EQ(r.map.cols(), static_cast<int>(std::floor((b.max.x() - b.min.x()) / 0.01 + 1e-9)) + 1);
  EXPECT_EQ(r.map.rows(), static_cast<int>(std::floor((b.max.y() - b.min.y()) / 0.01 + 1e-9)) + 1);
  EXPECT_EQ(r.map.z_ref(), std::floor(b.min.z()));
  EXPECT_EQ(r.stats.points_in, cloud.size());
  EXPECT_EQ(r.stats.points_used, cloud.size());
  EXPECT_EQ(r.stats.dropped_crop, 0u);
  EXPECT_EQ(r.stats.dropped_outside, 0u);
  ExpectMatchesReference(r.map, cloud);
  const auto range = r.map.ElevationRange();
  ASSERT_TRUE(range.has_value());
  EXPECT_GE(range->first, b.min.z());
  EXPECT_LE(range->second, b.max.z());
  // Three points by hand: two share a cell.
  PointCloud three;
  three.points = {{0.0, 0.0, 1.0}, {0.004, 0.006, 3.0}, {0.02, 0.0, 2.0}};
  const ElevationMap small = BuildElevationMap(three, mo).map;
  EXPECT_EQ(small.cols(), 3);
  EXPECT_EQ(small.rows(), 1);
  EXPECT_DOUBLE_EQ(*small.elevation({0, 0}), 2.0);
  EXPECT_FALSE(small.valid({1, 0}));
  EXPECT_DOUBLE_EQ(*small.elevation({2, 0}), 2.0);
  EXPECT_EQ(small.point_count({0, 0}), 2u);
  // The moments are local: x, y from the cell centre, z from z_ref = 1.
  const CellMoments& m = small.moments({0, 0});
  EXPECT_NEAR(m.sx, -0.005 + -0.001, 1e-15);
  EXPECT_NEAR(m.sy, -0.005 + 0.001, 1e-15);
  EXPECT_DOUBLE_EQ(m.sz, 0.0 + 2.0);
  EXPECT_DOUBLE_EQ(m.szz, 4.0);
}

TEST(BuildElevationMap, PointsOnCellBoundaries) {
  GridGeometry g;
  g.resolution_m = 0.01;
  g.cols = 400;
  g.rows = 400;
  // docs/MAP_FORMAT.md, "The grid" / Table 6: 1.98 m is cell 198, not 197 (1.98 / 0.01 =
  // 197.99999999999997).
  EXPECT_EQ(g.CellAt({1.98, 1.73})->i, 198);
  EXPECT_EQ(g.CellAt({1.98, 1.73})->j, 173);
  EXPECT_EQ(g.CellAt({1.02, 1.13})->i, 102);
  EXPECT_EQ(g.CellAt({0.99, 1.13})->i, 99);
  for (int k = 0; k < 400; ++k) {
    const double x = k * 0.01;
    EXPECT_EQ(g.UncheckedCellAt({x, x}), (CellIndex{k, k})) << x;
    EXPECT_EQ(g.CellAt({x - 1e-6, 0.0}).has_value(), k > 0);
  }
  EXPECT_FALSE(g.CellAt({4.0, 0.0}).has_value());
  EXPECT_FALSE(g.CellAt({0.0, -1e-6}).has_value());
  // Built from points on a 1 cm lattice from 0: every lattice point is its own cell.
  PointCloud lattice;
  for (int j = 0; j <= 250; ++j) {
    for (int i = 0; i <= 250; ++i) lattice.points.emplace_back(i * 0.01, j * 0.01, 0.001 * i);
  }
  const MapBuildResult r = BuildElevationMap(lattice, MapOptions{});
  ASSERT_EQ(r.map.cols(), 251);
  ASSERT_EQ(r.map.rows(), 251);
  EXPECT_EQ(r.map.valid_cell_count(), 251u * 251u);
  EXPECT_EQ(r.stats.points_used, lattice.size());
  EXPECT_DOUBLE_EQ(*r.map.ElevationAt({1.98, 1.73}), 0.198);
}

TEST(BuildElevationMap, CropBoxAndUserOrigin) {
  const PointCloud cloud = SampleTerrain(*MakeTrainingTerrain(3), {5000.0, 0.002, 8, true});
  MapOptions crop;
  crop.resolution_m = 0.02;
  crop.crop = std::array<double, 6>{0.5, 2.5, 0.7, 2.2, -1.0, 0.1};
  std::size_t inside = 0;
  PointCloud kept;
  for (const auto& p : cloud.points) {
    const bool in = p.x() >= 0.5 && p.x() <= 2.5 && p.y() >= 0.7 && p.y() <= 2.2 && p.z() >= -1.0 &&
                    p.z() <= 0.1;
    inside += in;
    if (in) kept.points.push_back(p);
  }
  ASSERT_GT(inside, 0u);
  ASSERT_LT(inside, cloud.size());
  const MapBuildResult r = BuildElevationMap(cloud, crop);
  EXPECT_EQ(r.stats.points_in, cloud.size());
  EXPECT_EQ(r.stats.dropped_crop, cloud.size() - inside);
  EXPECT_EQ(r.stats.points_used, inside);
  EXPECT_EQ(r.stats.dropped_outside, 0u);
  const CloudBounds kb = ComputeBounds(kept);
  EXPECT_EQ(r.map.geometry().origin, Eigen::Vector2d(kb.min.x(), kb.min.y()));
  ExpectMatchesReference(r.map, kept);
  const auto range = r.map.ElevationRange();
  EXPECT_LE(range->second, 0.1);

  // A user origin inside the cloud: the points below it are dropped as outside.
  MapOptions user;
  user.resolution_m = 0.02;
  user.origin = Eigen::Vector2d(1.0, 1.2);
  std::size_t below = 0;
  PointCloud above;
  for (const auto& p : cloud.points) {
    const bool out =
        std::floor((p.x() - 1.0) / 0.02 + 1e-9) < 0 || std::floor((p.y() - 1.2) / 0.02 + 1e-9) < 0;
    below += out;
    if (!out) above.points.push_back(p);
  }
  const MapBuildResult u = BuildElevationMap(cloud, user);
  EXPECT_EQ(u.map.geometry().origin, Eigen::Vector2d(1.0, 1.2));
  EXPECT_EQ(u.stats.dropped_outside, below);
  EXPECT_EQ(u.stats.points_used, cloud.size() - below);
  EXPECT_EQ(u.stats.dropped_crop, 0u);
  ExpectMatchesReference(u.map, above);
  // An origin below the cloud leaves empty cells in front of it.
  user.origin = Eigen::Vector2d(-0.5, -0.5);
  const MapBuildResult low = BuildElevationMap(cloud, user);
  EXPECT_EQ(low.stats.dropped_outside, 0u);
  EXPECT_FALSE(low.map.valid({10, 10}));
  ExpectMatchesReference(low.map, cloud);
}

TEST(BuildElevationMap, FarFromTheOriginGivesTheSameElevations) {
  SampleOptions o;
  o.density_per_m2 = 20000.0;
  o.noise_sigma_m = 0.002;
  o.seed = 5;
  const PointCloud cloud = SampleTerrain(*MakeTrainingTerrain(5), o);
  PointCloud far = cloud;
  const Eigen::Vector3d shift(1000.0, -1000.0, 1000.0);
  for (auto& p : far.points) p += shift;
  const ElevationMap a = BuildElevationMap(cloud, MapOptions{}).map;
  const ElevationMap b = BuildElevationMap(far, MapOptions{}).map;
  ASSERT_EQ(a.cols(), b.cols());
  ASSERT_EQ(a.rows(), b.rows());
  EXPECT_EQ(b.z_ref(), a.z_ref() + 1000.0);
  std::size_t compared = 0;
  for (int j = 0; j < a.rows(); ++j) {
    for (int i = 0; i < a.cols(); ++i) {
      const CellIndex c{i, j};
      ASSERT_EQ(a.point_count(c), b.point_count(c)) << i << "," << j;
      if (!a.valid(c)) continue;
      EXPECT_NEAR(*b.elevation(c) - 1000.0, *a.elevation(c), 1e-9);
      // The local moments carry no trace of the offset.
      EXPECT_NEAR(b.moments(c).sx, a.moments(c).sx, 1e-9);
      EXPECT_NEAR(b.moments(c).sxx, a.moments(c).sxx, 1e-12);
      EXPECT_NEAR(b.moments(c).szz, a.moments(c).szz, 1e-9);
      ++compared;
    }
  }
  EXPECT_GT(compared, 80000u);
}

TEST(BuildElevationMap, BadInputThrows) {
  PointCloud cloud;
  cloud.points = {{0.0, 0.0, 0.0}, {1.0, 1.0, 0.1}};
  for (double res : {0.0, -1.0, double(NAN), double(INFINITY)}) {
    MapOptions o;
    o.resolution_m = res;
    ExpectInputError([&] { BuildElevationMap(cloud, o, "cloud.pcd"); }, "resolution", "res");
  }
  ExpectInputError([&] { BuildElevationMap(PointCloud{}, MapOptions{}, "empty.pcd"); }, "empty.pcd",
                   "empty");
  MapOptions nothing;
  nothing.crop = std::array<double, 6>{5.0, 6.0, 5.0, 6.0, -1.0, 1.0};
  ExpectInputError([&] { BuildElevationMap(cloud, nothing, "cloud.pcd"); }, "crop", "crop");
  MapOptions beyond;
  beyond.origin = Eigen::Vector2d(2.0, 0.0);
  ExpectInputError([&] { BuildElevationMap(cloud, beyond, "cloud.pcd"); }, "origin", "origin");
  beyond.origin = Eigen::Vector2d(NAN, 0.0);
  ExpectInputError([&] { BuildElevationMap(cloud, beyond, "cloud.pcd"); }, "origin", "NaN origin");
  PointCloud with_nan = cloud;
  with_nan.points.emplace_back(0.5, NAN, 0.0);
  ExpectInputError([&] { BuildElevationMap(with_nan, MapOptions{}, "cloud.pcd"); }, "index 2",
                   "NaN point");
  MapOptions fine;
  fine.resolution_m = 1e-5;  // 1e10 cells
  ExpectInputError([&] { BuildElevationMap(cloud, fine, "cloud.pcd"); }, "cells", "too many");
}

// ---------------------------------------------------------------------------------------------
// Real clouds (FOOTHOLD_SHARED_DATA_DIR/plane_seg)

TEST(BuildElevationMap, RealClouds) {
  const std::string base = std::string(FOOTHOLD_SHARED_DATA_DIR) + "/plane_seg/";
  struct RealCloud {
    std::string file;
    std::size_t points;
    double resolution_m;
    bool lattice;  // x, y on a lattice of the resolution (the staircase: voxelised upstream)
  };
  for (const RealCloud& rc :
       {RealCloud{"terrain_med.pcd", 68913, 0.05, false},
        RealCloud{"tilted-steps.pcd", 181648, 0.02, false},
        RealCloud{"anymal_ori_entrance_stair_climb_06.pcd", 107772, 0.02, true}}) {
    SCOPED_TRACE(rc.file);
    const CloudReadResult read = ReadPointCloud(base + rc.file);
    ASSERT_EQ(read.points_read, rc.points);
    const PointCloud& cloud = read.cloud;
    MapOptions o;
    o.resolution_m = rc.resolution_m;
    const MapBuildResult r = BuildElevationMap(cloud, o, rc.file);
    const CloudBounds b = ComputeBounds(cloud);
    EXPECT_EQ(r.stats.points_used, cloud.size());
    const double shift = rc.lattice ? 0.5 * rc.resolution_m : 0.0;  // docs/MAP_FORMAT.md
    EXPECT_EQ(r.stats.lattice_origin, rc.lattice);
    EXPECT_EQ(r.map.geometry().origin, Eigen::Vector2d(b.min.x() - shift, b.min.y() - shift));
    EXPECT_EQ(
        r.map.cols(),
        static_cast<int>(std::floor((b.max.x() - b.min.x() + shift) / rc.resolution_m + 1e-9)) + 1);
    ExpectMatchesReference(r.map, cloud);
    const auto range = r.map.ElevationRange();
    ASSERT_TRUE(range.has_value());
    EXPECT_GE(range->first, b.min.z());
    EXPECT_LE(range->second, b.max.z());
    const std::string path = ScratchPath("real.map");
    SaveElevationMap(path, r.map);
    ExpectSameMap(r.map, LoadElevationMap(path));
  }
}

TEST(BuildElevationMap, GridOverTheLimitIsRejectedBeforeAllocating) {
  // Two points 150 m apart at 1 cm: 15001 x 15001 = 2.25e8 cells, 40 GB with the features.
  PointCloud cloud;
  cloud.points = {{0.0, 0.0, 0.0}, {150.0, 150.0, 0.0}};
  try {
    BuildElevationMap(cloud, MapOptions{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "a map of points, whose points span 150 m x 150 m, at resolution 0.01 m would have "
              "15001 x 15001 = 225030001 cells (39.6 GB with its features), more than the "
              "limit of 4.29 GB (24403223 cells); crop the cloud (--crop) or use a coarser "
              "resolution");
  }
  // The same extent at 10 cm is fine; 49 m x 49 m at 1 cm fits (the limit follows from the
  // 4 GiB a map and its features may take, kMaxMapBytes).
  MapOptions coarse;
  coarse.resolution_m = 0.1;
  EXPECT_EQ(BuildElevationMap(cloud, coarse).map.geometry().cell_count(), 1501u * 1501u);
  EXPECT_GE(kMaxMapCells, 4901u * 4901u);
  EXPECT_EQ(kMaxMapCells, kMaxMapBytes / 176u);
  EXPECT_EQ(kMapBytesPerCell, 176u);
  // 4940 x 4940 = 24403600 cells is just over; 4939 x 4940 = 24398660 just under.
  ExpectInputError([&] { RequireGridWithinLimit(4940, 4940, 49.39, 49.39, 0.01, "cloud 'c.pcd'"); },
                   "cloud 'c.pcd'", "just over");
  EXPECT_NO_THROW(RequireGridWithinLimit(4939, 4940, 49.38, 49.39, 0.01, "c"));
  // The 18-byte cloud of two points 70.7 m apart (5e7 cells at 1 cm, a 4.6 GB map file before
  // the limit followed from memory) is refused before anything is allocated.
  PointCloud far;
  far.points = {{0.0, 0.0, 0.0}, {70.7, 70.7, 0.0}};
  ExpectInputError([&] { BuildElevationMap(far, MapOptions{}, "cloud 'two.xyz'"); },
                   "cloud 'two.xyz', whose points span 70.7 m x 70.7 m, at resolution 0.01 m "
                   "would have 7071 x 7071 = 49999041 cells (8.8 GB with its features)",
                   "two points 70.7 m apart");
}

TEST(BuildElevationMap, NonRepresentableCoordinatesNameThePoint) {
  PointCloud cloud;
  cloud.points = {{0.0, 0.0, 0.0}, {1.0, 1.0, 0.1}, {0.5, 0.5, 1e200}};
  ExpectInputError([&] { BuildElevationMap(cloud, MapOptions{}); },
                   "points has a point beyond the coordinate limit of +-1e6 m "
                   "(kMaxPointCoordinateM): (0.5, 0.5, 1e+200) at index 2",
                   "1e200");
}

TEST(BuildElevationMap, OriginThatLeavesNoPointIsNamed) {
  // Points at (0, 1) and (1, 0): the origin (0.5, 0.5) lies inside their box, yet no point has
  // both x >= 0.5 and y >= 0.5.
  PointCloud cloud;
  cloud.points = {{0.0, 1.0, 0.0}, {1.0, 0.0, 0.0}};
  MapOptions o;
  o.origin = Eigen::Vector2d(0.5, 0.5);
  ExpectInputError([&] { BuildElevationMap(cloud, o, "point cloud 'c.xyz'"); },
                   "map option origin (0.5, 0.5) for point cloud 'c.xyz' leaves no point in the "
                   "grid: the points span x [0, 1] and y [0, 1] m",
                   "diagonal");
  o.origin = Eigen::Vector2d(0.0, 0.0);
  EXPECT_EQ(BuildElevationMap(cloud, o).stats.points_used, 2u);
  const auto extent = ComputeCroppedExtent(cloud, std::nullopt, Eigen::Vector2d(0.5, 0.5));
  ASSERT_TRUE(extent.has_value());
  EXPECT_EQ(extent->kept, 2u);
  EXPECT_EQ(extent->at_or_above_origin, 0u);
  EXPECT_FALSE(MapOriginProblem({0.0, 0.0}, extent->bounds, 2).has_value());
  EXPECT_TRUE(MapOriginProblem({0.0, 1.5}, extent->bounds, 2).has_value());
}

TEST(MapIo, LyingHeaderIsOneErrorBeforeAnyAllocation) {
  // A 64-byte file whose header claims 4000 x 4000 cells (1.3 GB of body): rejected from the file
  // size; and one that claims 60000 x 60000 from the limit. Neither allocates the grid.
  const ElevationMap map = StepMap(0.02).map;
  const std::string good_path = ScratchPath("lying_good.map");
  SaveElevationMap(good_path, map);
  const std::string header = ReadBytes(good_path).substr(0, 64);
  const std::string path = ScratchPath("lying.map");
  struct Case {
    std::uint32_t cols, rows;
    std::string message;
  };
  const std::vector<Case> cases = {
      {4000, 4000,
       "map file '" + path +
           "' is truncated: a 4000 x 4000 map takes 1344000064 bytes but the file has 64"},
      {60000, 60000,
       "map file '" + path +
           "' declares a grid of 60000 x 60000 = 3600000000 cells in its header, more than the "
           "limit of 24403223 cells (4294967296 bytes with the features; a corrupt header, or a "
           "map too large to load; its file has "
           "64 bytes)"},
  };
  for (const Case& c : cases) {
    std::string bytes = header;
    PutLE<std::uint32_t>(bytes, 16, c.cols);
    PutLE<std::uint32_t>(bytes, 20, c.rows);
    PutLE<std::uint64_t>(bytes, 56, std::uint64_t{c.cols} * c.rows);
    std::ofstream(path, std::ios::binary).write(bytes.data(), 64);
    try {
      LoadElevationMap(path);
      ADD_FAILURE() << c.cols << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), c.message);
    }
  }
}

}  // namespace
}  // namespace foothold
