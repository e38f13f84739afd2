// `foothold map` end to end: the built CLI on real and broken clouds.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "foothold/base/file_util.h"
#include "foothold/io/point_cloud_io.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/map_io.h"
#include "foothold_testing/png_bytes.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

namespace fs = std::filesystem;

struct RunResult {
  int status{-1};
  std::string out, err;
};

// Runs `foothold map` with `args` (already shell-quoted where needed).
RunResult RunCli(const std::string& args, const fs::path& err_file) {
  const std::string cmd = std::string(FOOTHOLD_CLI) + " map " + args + " 2> " + err_file.string();
  RunResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof(buf), pipe)) > 0) r.out.append(buf, n);
  const int raw = ::pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.err = ReadWholeFile(err_file.string(), "stderr capture");
  return r;
}

class MapCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::foothold::testing::ScratchDir() /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "in");
    fs::create_directories(dir_ / "out");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string In(const std::string& name) const { return (dir_ / "in" / name).string(); }
  std::string Out(const std::string& name) const { return (dir_ / "out" / name).string(); }
  fs::path ErrFile() const { return dir_ / "stderr.txt"; }
  void Write(const std::string& name, const std::string& bytes) const {
    std::ofstream f(In(name), std::ios::binary);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  fs::path dir_;
};

const std::string kTerrainMed =
    std::string(FOOTHOLD_SHARED_DATA_DIR) + "/plane_seg/terrain_med.pcd";

TEST_F(MapCliTest, RealCloudJson) {
  const std::string out = Out("terrain_med.map");
  const RunResult r = RunCli(kTerrainMed + " -o " + out + " --resolution 0.05 --json", ErrFile());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const nlohmann::json j = nlohmann::json::parse(r.out);
  // Exactly the documented keys.
  std::set<std::string> keys;
  for (const auto& item : j.items()) keys.insert(item.key());
  EXPECT_EQ(keys, (std::set<std::string>{"points_read", "points_used", "points_dropped", "cols",
                                         "rows", "valid_cells", "filled_cells", "unknown_cells",
                                         "fill_holes", "coverage", "lattice_origin", "origin",
                                         "resolution", "z_min", "z_max"}));
  EXPECT_EQ(j["points_read"], 68913);  // data/README.md
  EXPECT_EQ(j["points_used"], 68913);
  EXPECT_EQ(j["points_dropped"]["nonfinite"], 0);
  EXPECT_EQ(j["points_dropped"]["crop"], 0);
  EXPECT_EQ(j["points_dropped"]["outside"], 0);
  EXPECT_EQ(j["resolution"], 0.05);
  // The same map the library builds.
  const CloudReadResult read = ReadPointCloud(kTerrainMed);
  MapOptions o;
  o.resolution_m = 0.05;
  const ElevationMap expected = BuildElevationMap(read.cloud, o).map;
  const CloudBounds b = ComputeBounds(read.cloud);
  EXPECT_EQ(j["cols"], expected.cols());
  EXPECT_EQ(j["rows"], expected.rows());
  EXPECT_EQ(j["cols"], 129);  // 6.4 m / 5 cm
  EXPECT_EQ(j["rows"], 123);
  EXPECT_EQ(j["valid_cells"], expected.valid_cell_count());
  EXPECT_EQ(j["origin"][0].get<double>(), b.min.x());
  EXPECT_EQ(j["origin"][1].get<double>(), b.min.y());
  EXPECT_EQ(j["z_min"].get<double>(), expected.ElevationRange()->first);
  EXPECT_EQ(j["z_max"].get<double>(), expected.ElevationRange()->second);
  EXPECT_GE(j["z_min"].get<double>(), b.min.z());
  EXPECT_LE(j["z_max"].get<double>(), b.max.z());
  const ElevationMap loaded = LoadElevationMap(out);
  ASSERT_EQ(loaded.all_moments().size(), expected.all_moments().size());
  EXPECT_EQ(std::memcmp(loaded.all_moments().data(), expected.all_moments().data(),
                        expected.all_moments().size() * sizeof(CellMoments)),
            0);
}

TEST_F(MapCliTest, TextOutputCropAndOrigin) {
  const std::string out = Out("crop.map");
  const RunResult r = RunCli(
      kTerrainMed + " -o " + out + " --resolution 0.1 --crop=-1,1,-1,1,-5,5 --origin=-1.5,-0.5",
      ErrFile());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("read 68913 points"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("wrote " + out), std::string::npos) << r.out;
  // Counts agree with the library.
  const CloudReadResult read = ReadPointCloud(kTerrainMed);
  MapOptions o;
  o.resolution_m = 0.1;
  o.crop = std::array<double, 6>{-1, 1, -1, 1, -5, 5};
  o.origin = Eigen::Vector2d(-1.5, -0.5);
  const MapBuildResult expected = BuildElevationMap(read.cloud, o);
  EXPECT_GT(expected.stats.dropped_crop, 0u);
  EXPECT_GT(expected.stats.dropped_outside, 0u);
  EXPECT_NE(
      r.out.find("used " + std::to_string(expected.stats.points_used) + ", dropped " +
                 std::to_string(expected.stats.dropped_crop + expected.stats.dropped_outside)),
      std::string::npos)
      << r.out;
  const ElevationMap loaded = LoadElevationMap(out);
  EXPECT_EQ(loaded.geometry().origin, Eigen::Vector2d(-1.5, -0.5));
  EXPECT_EQ(loaded.valid_cell_count(), expected.map.valid_cell_count());
}

// Six bounds with some left empty, named bounds and the whole box with far bounds keep the same
// points.
TEST_F(MapCliTest, CropBoundsMayBeLeftEmptyOrNamed) {
  std::set<std::string> used;
  for (const std::string crop : {"-1e9,1e9,-1e9,1e9,-1e9,0.3", ",,,,,0.3", "' , ,,, ,0.3'",
                                 "zmax=0.3", "zmax=0.3,xmin=-1e9"}) {
    SCOPED_TRACE(crop);
    const RunResult r = RunCli(
        kTerrainMed + " -o " + Out("c.map") + " --resolution 0.1 --json --crop " + crop, ErrFile());
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_GT(j["points_dropped"]["crop"].get<int>(), 1000);
    used.insert(j["points_used"].dump());
  }
  EXPECT_EQ(used.size(), 1u);
}

// The cinder blocks at the default 1 cm: a median one point a measured cell, 22.8 % of their
// ground measured; the warning names the resolution that measures most of it.
TEST_F(MapCliTest, ASparseCloudIsWarnedAboutWithAResolutionThatSuits) {
  const RunResult text = RunCli(kTerrainMed + " -o " + Out("fine.map"), ErrFile());
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("coverage: the measured cells cover 22.8 % of the 18.250 m^2 the points "
                          "reach (blocks of 0.1 m), a median 1 point a measured cell"),
            std::string::npos)
      << text.out;
  EXPECT_NE(text.err.find("foothold: warning: point cloud '" + kTerrainMed +
                          "': the points are sparse for 0.01 m cells: they measure 22.8 % of the "
                          "ground they reach, and the hole filling gave more cells a height"),
            std::string::npos)
      << text.err;
  EXPECT_NE(text.err.find("; --resolution 0.05 measures 83.5 %"), std::string::npos) << text.err;
  const RunResult json = RunCli(kTerrainMed + " -o " + Out("fine.map") + " --json", ErrFile());
  ASSERT_EQ(json.status, 0) << json.err;
  const nlohmann::json c = nlohmann::json::parse(json.out)["coverage"];
  EXPECT_TRUE(c["sparse"].get<bool>());
  EXPECT_NEAR(c["suggested_resolution"].get<double>(), 0.05, 1e-12);
  EXPECT_NEAR(c["measured_share"].get<double>(), 0.228, 5e-4);
  EXPECT_EQ(c["median_points_per_cell"], 1);
  // At the suggested resolution the map is not sparse and nothing is said.
  const RunResult coarse =
      RunCli(kTerrainMed + " -o " + Out("coarse.map") + " --resolution 0.05 --json", ErrFile());
  ASSERT_EQ(coarse.status, 0) << coarse.err;
  EXPECT_EQ(coarse.err, "");
  const nlohmann::json cc = nlohmann::json::parse(coarse.out)["coverage"];
  EXPECT_FALSE(cc["sparse"].get<bool>());
  EXPECT_TRUE(cc["suggested_resolution"].is_null());
}

TEST_F(MapCliTest, BadInputFailsNamingItAndWritesNothing) {
  // Inputs made here, byte by byte.
  {
    std::mt19937_64 rng(5);
    std::string random(4096, '\0');
    for (auto& c : random) c = static_cast<char>(rng() & 0xFF);
    Write("random.pcd", random);
    Write("random.xyz", random);
  }
  Write("empty.pcd", "");
  Write("nan.xyz", "nan nan nan\nNaN 1 2\n1 inf 3\n");
  Write("truncated.pcd",
        "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
        "WIDTH 10\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 10\nDATA ascii\n"
        "0 0 0\n0.1 0 0\n0.2 0 0\n");
  {
    const std::string real = ReadWholeFile(kTerrainMed, "cloud");
    Write("half.pcd", real.substr(0, real.size() / 2));
  }
  Write("good.xyz", "0 0 0\n0.1 0.1 0.01\n0.2 0.05 0.02\n");
  fs::create_directories(In("folder.pcd"));

  struct Case {
    std::string args;
    std::string needle;  // what the message must name
  };
  const std::vector<Case> cases = {
      {In("random.pcd"), In("random.pcd")},
      {In("random.xyz"), In("random.xyz")},
      {In("empty.pcd"), In("empty.pcd")},
      {In("nan.xyz"), In("nan.xyz")},
      {In("truncated.pcd"), In("truncated.pcd")},
      {In("half.pcd"), In("half.pcd")},
      {In("folder.pcd"), In("folder.pcd")},
      {In("missing.pcd"), In("missing.pcd")},
      {In("good.xyz") + " --resolution abc", "--resolution"},
      {In("good.xyz") + " --resolution 0", "--resolution"},
      {In("good.xyz") + " --resolution=-1", "--resolution"},
      {In("good.xyz") + " --resolution nan", "--resolution"},
      {In("good.xyz") + " --origin 1", "--origin"},
      {In("good.xyz") + " --crop 0,1,0,1", "--crop"},
      {In("good.xyz") + " --crop 1,0,0,1,0,1", "--crop"},
      {In("good.xyz") + " --crop zmax=1,zmax=2", "--crop: zmax is given twice"},
      {In("good.xyz") + " --crop top=1", "--crop: 'top=1' is not a named bound"},
      {In("good.xyz") + " --crop zmax=abc", "--crop"},
      {In("good.xyz") + " --crop zmin=2,zmax=1", "--crop: ZMIN must not exceed ZMAX"},
      {In("good.xyz") + " --crop ,,,,", "--crop: expected six comma-separated bounds"},
      {In("good.xyz") + " --crop 5,6,5,6,-1,1", In("good.xyz")},  // keeps nothing
      {In("good.xyz") + " --origin 1,1", In("good.xyz")},         // beyond every point
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    for (const bool json : {false, true}) {
      const std::string out = Out("result.map");
      const RunResult r = RunCli(c.args + " -o " + out + (json ? " --json" : ""), ErrFile());
      EXPECT_NE(r.status, 0);
      EXPECT_EQ(r.out, "");
      EXPECT_NE(r.err.find("foothold: error: "), std::string::npos) << r.err;
      EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;  // one line
      EXPECT_FALSE(fs::exists(out));
      EXPECT_TRUE(fs::is_empty(dir_ / "out"));  // no temporary file left either
    }
  }
  // The good file works, so the failures above are the inputs' fault.
  const RunResult ok = RunCli(In("good.xyz") + " -o " + Out("good.map") + " --json", ErrFile());
  EXPECT_EQ(ok.status, 0) << ok.err;
  const nlohmann::json j = nlohmann::json::parse(ok.out);
  EXPECT_EQ(j["cols"], 21);
  EXPECT_EQ(j["rows"], 11);
  EXPECT_EQ(j["valid_cells"], 3);
  EXPECT_EQ(j["z_max"], 0.02);
  // An output folder that does not exist: named, nothing written.
  const RunResult no_dir = RunCli(In("good.xyz") + " -o " + Out("no/such/x.map"), ErrFile());
  EXPECT_NE(no_dir.status, 0);
  EXPECT_NE(no_dir.err.find(Out("no/such/x.map")), std::string::npos) << no_dir.err;
}

TEST_F(MapCliTest, OutputThatIsTheInputIsRefusedAndTheInputKept) {
  const std::string cloud = "0 0 0\n0.1 0.1 0.01\n0.2 0.05 0.02\n";
  Write("c.xyz", cloud);
  fs::create_symlink(In("c.xyz"), In("link.xyz"));
  fs::create_hard_link(In("c.xyz"), In("hard.xyz"));
  for (const std::string& output : {In("c.xyz"), In("link.xyz"), In("hard.xyz")}) {
    SCOPED_TRACE(output);
    const RunResult r = RunCli(In("c.xyz") + " -o " + output, ErrFile());
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.err, "foothold: error: -o/--output '" + output + "' is the same file as CLOUD '" +
                         In("c.xyz") +
                         "'; writing it would destroy the input, so choose another output path\n");
    EXPECT_EQ(ReadWholeFile(In("c.xyz"), "cloud"), cloud);
  }
}

TEST_F(MapCliTest, OriginThatLeavesNoPointIsAnOptionError) {
  Write("diag.xyz", "0 1 0\n1 0 0\n");
  for (const std::string origin : {"0.5,0.5", "5,5"}) {
    SCOPED_TRACE(origin);
    const RunResult r =
        RunCli(In("diag.xyz") + " --origin " + origin + " -o " + Out("d.map"), ErrFile());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("--origin " + origin + " for point cloud '" + In("diag.xyz") +
                         "' leaves no point in the grid: the points span x [0, 1] and y [0, 1] m"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(Out("d.map")));
  }
  const RunResult ok = RunCli(In("diag.xyz") + " --origin=-1,-1 -o " + Out("d.map"), ErrFile());
  EXPECT_EQ(ok.status, 0) << ok.err;
}

TEST_F(MapCliTest, OversizedGridAndFarPointsNameTheCloud) {
  Write("wide.xyz", "0 0 0\n150 150 0\n");
  const RunResult wide = RunCli(In("wide.xyz") + " -o " + Out("w.map"), ErrFile());
  EXPECT_EQ(wide.status, 1);
  EXPECT_NE(wide.err.find("a map of point cloud '" + In("wide.xyz") +
                          "', whose points span 150 m x 150 m, at resolution 0.01 m would have "
                          "15001 x 15001 = 225030001 cells"),
            std::string::npos)
      << wide.err;
  EXPECT_NE(wide.err.find("crop the cloud (--crop) or use a coarser resolution"),
            std::string::npos);
  Write("far.xyz", "0 0 0\n1 1 0\n0.5 0.5 1e200\n");
  const RunResult far = RunCli(In("far.xyz") + " -o " + Out("f.map"), ErrFile());
  EXPECT_EQ(far.status, 1);
  EXPECT_EQ(far.err, "foothold: error: point cloud '" + In("far.xyz") +
                         "' has point 2 with z = 1e+200 m, beyond the coordinate "
                         "limit of +-1000000 m (a unit or a corrupt value?)\n");
  EXPECT_TRUE(fs::is_empty(dir_ / "out"));
}

// ---------------------------------------------------------------------------------------------
// Elevation images (foothold map IMAGE.png, docs/RASTER.md)

TEST_F(MapCliTest, ImageBadOptionsAndFilesExitWithTheirStatusAndWriteNothing) {
  using ::foothold::testing::MakePng;
  // 8-bit 2 x 2 grey, 16-bit 2 x 1 grey, an RGB image with a coloured pixel, text named .png.
  Write("g8.png", MakePng(2, 2, 8, ::foothold::testing::kPngGray, {0, 10, 20, 255}));
  Write("g16.png", MakePng(2, 1, 16, ::foothold::testing::kPngGray, {300, 40000}));
  Write("colour.png", MakePng(2, 1, 8, ::foothold::testing::kPngRgb, {1, 1, 1, 9, 8, 9}));
  Write("text.png", "not an image\n");
  Write("good.xyz", "0 0 0\n0.1 0.1 0.01\n");
  struct Case {
    std::string args;
    int status;
    std::string needle;
  };
  const std::string ok = " --resolution 0.04 --height-range 0,1";
  const std::vector<Case> cases = {
      {In("g8.png") + " --height-range 0,1", 2, "--resolution is required for the elevation image"},
      {In("g8.png") + " --resolution 0.04", 2, "--height-range ZMIN,ZMAX is required"},
      {In("g8.png") + " --resolution 0.04 --height-range 1,0", 2,
       "--height-range: ZMIN must be below ZMAX, got '1,0'"},
      {In("g8.png") + " --resolution 0.04 --height-range 1,1", 2, "--height-range: ZMIN must"},
      {In("g8.png") + " --resolution 0.04 --height-range 0,nan", 2, "--height-range"},
      {In("g8.png") + " --resolution 0 --height-range 0,1", 2, "--resolution"},
      {In("g8.png") + ok + " --crop 0,1,0,1,0,1", 2, "--crop applies to point clouds only"},
      {In("g8.png") + ok + " --empty-value 300", 2,
       "--empty-value 300 for the elevation image '" + In("g8.png") +
           "' is above the largest grey value 255 of an 8-bit image"},
      {In("g8.png") + ok + " --empty-value -1", 2,
       "--empty-value: '-1' is neither 'none' nor a whole number from 0 to 65535"},
      {In("g8.png") + ok + " --empty-value x", 2, "--empty-value: 'x' is neither"},
      {In("g8.png") + ok + " --empty-value 70000", 2, "--empty-value"},
      {In("good.xyz") + " --height-range 0,1", 2,
       "--height-range applies to elevation images (.png) only"},
      {In("good.xyz") + " --empty-value 0", 2, "--empty-value applies to elevation images"},
      {In("text.png") + ok, 1, "PNG image '" + In("text.png") + "' is not a PNG image"},
      {In("colour.png") + ok, 1, "is not greyscale: pixel (x 1, y 0) has R, G, B = 9, 8, 9"},
      {In("missing.png") + ok, 1, In("missing.png")},
      {In("g8.png") + ok + " --empty-value 255", 0, ""},  // control: these options work
      {In("g16.png") + ok + " --empty-value 300", 0, ""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const std::string out = Out("image.map");
    const RunResult r = RunCli(c.args + " -o " + out, ErrFile());
    EXPECT_EQ(r.status, c.status) << r.err;
    if (c.status == 0) {
      EXPECT_TRUE(fs::exists(out));
      fs::remove(out);
      continue;
    }
    EXPECT_EQ(r.out, "");
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(fs::is_empty(dir_ / "out"));
  }
}

TEST_F(MapCliTest, SixteenBitImageJsonAndText) {
  using ::foothold::testing::MakePng;
  // 3 x 2, 16-bit grey + alpha: grey 0 (empty), a transparent pixel, and four heights.
  Write("ga16.png", MakePng(3, 2, 16, ::foothold::testing::kPngGrayAlpha,
                            {0, 65535, 65535, 65535, 100, 0, 1, 65535, 2, 65535, 3, 65535}));
  const std::string out = Out("ga16.map");
  const RunResult r = RunCli(In("ga16.png") + " --resolution 0.02 --height-range 0.5,1.5 " +
                                 "--origin 1,2 -o " + out + " --json",
                             ErrFile());
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["image"], In("ga16.png"));
  EXPECT_EQ(j["bit_depth"], 16);
  EXPECT_EQ(j["pixels"], 6);
  EXPECT_EQ(j["empty_pixels"], 2);
  EXPECT_EQ(j["empty_value_pixels"], 1);
  EXPECT_EQ(j["transparent_pixels"], 1);
  EXPECT_EQ(j["empty_value"], 0);
  EXPECT_EQ(j["height_range"], nlohmann::json::array({0.5, 1.5}));
  EXPECT_EQ(j["cols"], 3);
  EXPECT_EQ(j["rows"], 2);
  EXPECT_EQ(j["valid_cells"], 4);
  EXPECT_EQ(j["origin"], nlohmann::json::array({1.0, 2.0}));
  EXPECT_EQ(j["z_max"], 1.5);
  // 2 cm radius at 2 cm cells: the cell and its 4 neighbours; 5 cm: 21 cells.
  EXPECT_EQ(j["pca_radii"][0]["disk_cells"], 5);
  EXPECT_EQ(j["pca_radii"][0]["usable"], true);
  const ElevationMap map = LoadElevationMap(out);
  ASSERT_TRUE(map.valid({1, 1}));
  EXPECT_EQ(*map.elevation({1, 1}), 1.5);                         // top-middle pixel, grey 65535
  EXPECT_FALSE(map.valid({0, 1}));                                // top-left, grey 0
  EXPECT_FALSE(map.valid({2, 1}));                                // top-right, transparent
  EXPECT_NEAR(*map.elevation({2, 0}), 0.5 + 3.0 / 65535, 1e-15);  // bottom-right, grey 3
  fs::remove(out);
  const RunResult text = RunCli(In("ga16.png") + " --resolution 0.04 --height-range 0.5,1.5 " +
                                    "--empty-value none -o " + out,
                                ErrFile());
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("read 6 pixels (3 x 2, 16-bit)"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("empty 1 pixels (no empty grey value, transparent: 1); grey 0 .. 65535 "
                          "spans heights [0.5,1.5] m"),
            std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("PCA radius 0.02 m covers 1 cell: fewer than the 3 points a PCA needs"),
            std::string::npos)
      << text.out;
}

TEST_F(MapCliTest, RealElevationImage) {
  const std::string image =
      std::string(FOOTHOLD_SHARED_DATA_DIR) + "/elevation_mapping_cupy/real_stairs_125cm.png";
  if (!fs::exists(image)) GTEST_SKIP() << "test data not found: " << image;
  const RunResult r =
      RunCli(image + " --resolution 0.04 --height-range 0,1.25 -o " + Out("stairs.map") + " --json",
             ErrFile());
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["pixels"], 8662);  // 122 x 71
  EXPECT_EQ(j["empty_pixels"], 1028);
  EXPECT_EQ(j["valid_cells"], 8662 - 1028);
  EXPECT_EQ(j["z_max"], 194 / 255.0 * 1.25);      // the brightest pixel
  EXPECT_EQ(j["pca_radii"][0]["usable"], false);  // 2 cm at 4 cm cells: the cell alone
  EXPECT_EQ(j["pca_radii"][1]["disk_cells"], 5);
}

}  // namespace
}  // namespace foothold
