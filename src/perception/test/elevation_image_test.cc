// ElevationMapFromImage: grey values to heights, image rows to map rows, empty pixels, errors, and
// the two real elevation_mapping_cupy images (FOOTHOLD_SHARED_DATA_DIR/elevation_mapping_cupy).
#include "foothold/perception/elevation_image.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/io/png.h"
#include "foothold/perception/feature_map.h"
#include "foothold/perception/map_io.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

GrayImage Gray(int width, int height, int bit_depth, std::vector<std::uint16_t> values) {
  GrayImage g;
  g.width = width;
  g.height = height;
  g.bit_depth = bit_depth;
  g.values = std::move(values);
  g.transparent.assign(g.pixel_count(), 0);
  return g;
}

ElevationImageOptions Options(double resolution, double z_min, double z_max) {
  ElevationImageOptions o;
  o.resolution_m = resolution;
  o.z_min_m = z_min;
  o.z_max_m = z_max;
  return o;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(ElevationImage, EightBitHeightsAreExactAndRowZeroIsTheLargestY) {
  // 3 x 2 pixels; row 0 (top) holds 10, 0, 255 and row 1 holds 1, 128, 254.
  const GrayImage g = Gray(3, 2, 8, {10, 0, 255, 1, 128, 254});
  const ElevationImageResult r = ElevationMapFromImage(g, Options(0.04, 0.25, 2.8), "e8.png");
  const ElevationMap& map = r.map;
  EXPECT_EQ(map.cols(), 3);
  EXPECT_EQ(map.rows(), 2);
  EXPECT_EQ(map.resolution_m(), 0.04);
  EXPECT_EQ(map.geometry().origin, Eigen::Vector2d(0.0, 0.0));
  EXPECT_EQ(map.z_ref(), 0.0);  // floor(z_min): heights are stored as they are computed
  const auto z = [](double v) { return 0.25 + v / 255.0 * (2.8 - 0.25); };
  EXPECT_EQ(*map.elevation({0, 1}), z(10));  // pixel (x 0, y 0): the top row is j = rows - 1
  EXPECT_FALSE(map.valid({1, 1}));           // grey 0: empty by default
  EXPECT_EQ(*map.elevation({2, 1}), 2.8);    // grey 255 is z_max
  EXPECT_EQ(*map.elevation({0, 0}), z(1));
  EXPECT_EQ(*map.elevation({1, 0}), z(128));
  EXPECT_EQ(*map.elevation({2, 0}), z(254));
  // One point at the cell centre: count 1 and only the z sums.
  const CellMoments& m = map.moments({1, 0});
  EXPECT_EQ(m.count, 1u);
  EXPECT_EQ(m.sx, 0.0);
  EXPECT_EQ(m.sxx, 0.0);
  EXPECT_EQ(m.szz, m.sz * m.sz);
  EXPECT_EQ(r.stats.pixels, 6u);
  EXPECT_EQ(r.stats.empty_pixels, 1u);
  EXPECT_EQ(r.stats.empty_value_pixels, 1u);
  EXPECT_EQ(r.stats.transparent_pixels, 0u);
  EXPECT_EQ(r.stats.bit_depth, 8);
}

TEST(ElevationImage, SixteenBitUsesAllSteps) {
  const GrayImage g = Gray(2, 2, 16, {65535, 1, 32768, 300});
  ElevationImageOptions o = Options(0.1, -3.5, 1.5);
  o.origin = {10.0, -2.0};
  o.empty_value = 300;  // beyond 8 bits: fine for a 16-bit image
  const ElevationImageResult r = ElevationMapFromImage(g, o, "e16.png");
  EXPECT_EQ(r.map.z_ref(), -4.0);
  EXPECT_DOUBLE_EQ(*r.map.elevation({0, 1}), 1.5);
  EXPECT_NEAR(*r.map.elevation({1, 1}), -3.5 + 5.0 / 65535, 1e-14);  // one step above z_min
  EXPECT_NEAR(*r.map.elevation({0, 0}), -3.5 + 32768.0 / 65535 * 5.0, 1e-14);
  EXPECT_FALSE(r.map.valid({1, 0}));
  EXPECT_EQ(r.stats.empty_value_pixels, 1u);
  EXPECT_EQ(r.map.geometry().CellCenter({0, 0}), Eigen::Vector2d(10.05, -1.95));
}

TEST(ElevationImage, NoEmptyValueAndTransparentPixels) {
  GrayImage g = Gray(2, 1, 8, {0, 0});
  ElevationImageOptions o = Options(0.02, 1.0, 2.0);
  o.empty_value = std::nullopt;
  const ElevationImageResult all = ElevationMapFromImage(g, o, "none.png");
  EXPECT_EQ(*all.map.elevation({0, 0}), 1.0);  // grey 0 is z_min itself
  EXPECT_EQ(all.stats.empty_pixels, 0u);
  g.transparent = {1, 0};
  const ElevationImageResult half = ElevationMapFromImage(g, o, "alpha.png");
  EXPECT_FALSE(half.map.valid({0, 0}));
  EXPECT_TRUE(half.map.valid({1, 0}));
  EXPECT_EQ(half.stats.transparent_pixels, 1u);
  EXPECT_EQ(half.stats.empty_pixels, 1u);
}

TEST(ElevationImage, BadOptionsAndEmptyImagesNameTheInput) {
  const GrayImage g = Gray(2, 1, 8, {3, 0});
  struct Case {
    ElevationImageOptions options;
    std::string needle;
  };
  ElevationImageOptions big_empty = Options(0.02, 0, 1);
  big_empty.empty_value = 300;
  ElevationImageOptions far = Options(0.02, 0, 1);
  far.origin = {NAN, 0.0};
  for (const Case& c : std::vector<Case>{
           {Options(0.0, 0, 1),
            "the cell size of x.png must be a positive number of metres, got 0"},
           {Options(NAN, 0, 1), "the cell size of x.png"},
           {Options(0.02, 1, 1), "the height range of x.png must be finite with z_min below z_max"},
           {Options(0.02, 2, 1), "got [2, 1] m"},
           {Options(0.02, 0, INFINITY), "the height range of x.png"},
           {big_empty,
            "the empty value 300 for x.png is above the largest grey value 255 of an "
            "8-bit image"},
           {far, "the map origin (nan, 0) for x.png is not finite"}}) {
    EXPECT_NE(ErrorOf([&] { ElevationMapFromImage(g, c.options, "x.png"); }).find(c.needle),
              std::string::npos)
        << c.needle;
  }
  const GrayImage blank = Gray(2, 2, 16, {0, 0, 0, 0});
  EXPECT_NE(ErrorOf([&] { ElevationMapFromImage(blank, Options(0.02, 0, 1), "blank.png"); })
                .find("blank.png has no measured pixel: all 4 are empty (0 transparent, 4 with "
                      "the empty value)"),
            std::string::npos);
  // More pixels than a map may have cells (75 MB of test pixels): refused before the map is
  // allocated (7000 x 7000 was accepted when the limit was 5e7 cells).
  GrayImage huge = Gray(7000, 7000, 8, {});
  huge.values.resize(huge.pixel_count());
  huge.transparent.resize(huge.pixel_count());
  EXPECT_NE(ErrorOf([&] { ElevationMapFromImage(huge, Options(0.02, 0, 1), "huge.png"); })
                .find("huge.png has 7000 x 7000 = 49000000 pixels, more than the limit of "
                      "24403223 map cells (4294967296 bytes with the features)"),
            std::string::npos);
  EXPECT_FALSE(EmptyValueProblem(65535, 16).has_value());
  EXPECT_EQ(*EmptyValueProblem(65536, 16),
            "is above the largest grey value 65535 of a 16-bit image");
}

TEST(ElevationImage, SavesLoadsAndHasFeaturesOnlyWhereTheDiskHoldsThreeCells) {
  // A flat 8 x 8 image at 4 cm cells: the 2 cm disk is the cell alone (1 point, too few for a
  // PCA), the 5 cm disk is the cell and its 4 neighbours.
  const GrayImage g = Gray(8, 8, 8, std::vector<std::uint16_t>(64, 100));
  const ElevationImageResult r = ElevationMapFromImage(g, Options(0.04, 0.0, 1.0), "flat.png");
  const std::string path = ::foothold::testing::ScratchPath("flat.map");
  SaveElevationMap(path, r.map);
  const ElevationMap loaded = LoadElevationMap(path);
  EXPECT_EQ(loaded.valid_cell_count(), 64u);
  const FeatureMap f = ComputeFeatureMapFast(loaded);
  EXPECT_EQ(f.valid_count(0), 0u);
  EXPECT_EQ(f.at({4, 4}, 0).status, PcaStatus::kTooFewPoints);
  EXPECT_EQ(f.at({4, 4}, 1).points, 5u);
  ASSERT_TRUE(f.at({4, 4}, 1).valid);
  EXPECT_NEAR(f.at({4, 4}, 1).normal.z(), 1.0, 1e-12);
}

// Real images (third-party, FOOTHOLD_SHARED_DATA_DIR/README.md); skipped when absent.
std::string RealImage(const std::string& name) {
  return std::string(FOOTHOLD_SHARED_DATA_DIR) + "/elevation_mapping_cupy/" + name;
}

TEST(ElevationImageRealData, StaircaseMaps) {
  struct Real {
    std::string file;
    int width, height;
    std::size_t empty;
    double z_max;    // the range in the name, from z_min = 0
    int x, y, grey;  // a known pixel
  };
  for (const Real& c : {Real{"elevationMap_9_308cm.png", 267, 267, 43058, 3.08, 133, 133, 188},
                        Real{"real_stairs_125cm.png", 122, 71, 1028, 1.25, 61, 35, 79}}) {
    SCOPED_TRACE(c.file);
    const std::string path = RealImage(c.file);
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "test data not found: " << path;
    const GrayImage g = LoadGrayPng(path);
    EXPECT_EQ(g.bit_depth, 8);
    EXPECT_EQ(g.width, c.width);
    EXPECT_EQ(g.height, c.height);
    EXPECT_EQ(g.values[static_cast<std::size_t>(c.y * c.width + c.x)], c.grey);
    const ElevationImageResult r = ElevationMapFromImage(g, Options(0.04, 0.0, c.z_max), path);
    EXPECT_EQ(r.stats.pixels, static_cast<std::size_t>(c.width * c.height));
    EXPECT_EQ(r.stats.empty_pixels, c.empty);
    EXPECT_EQ(r.stats.transparent_pixels, 0u);  // real_stairs is RGBA, but opaque
    EXPECT_EQ(r.map.valid_cell_count(), r.stats.pixels - c.empty);
    EXPECT_EQ(*r.map.elevation({c.x, c.height - 1 - c.y}), c.grey / 255.0 * c.z_max);
  }
}

}  // namespace
}  // namespace foothold
