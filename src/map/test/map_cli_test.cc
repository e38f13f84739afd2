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

#include "foothold/core/file_util.h"
#include "foothold/io/point_cloud_io.h"
#include "foothold/map/elevation_map.h"
#include "foothold/map/map_io.h"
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
  EXPECT_EQ(keys,
            (std::set<std::string>{"points_read", "points_used", "points_dropped", "cols", "rows",
                                   "valid_cells", "filled_cells", "unknown_cells", "fill_holes",
                                   "lattice_origin", "origin", "resolution", "z_min", "z_max"}));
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

}  // namespace
}  // namespace foothold
