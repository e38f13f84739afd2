// `foothold export` end to end: the built program writes .npy and PNG layers that read back to
// the map's values, refuses bad options and inputs with their exit status, and writes nothing then.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "foothold/base/file_util.h"
#include "foothold/output/image.h"
#include "foothold/output/layer_export.h"
#include "foothold/perception/map_io.h"
#include "foothold_testing/cli_run.h"
#include "foothold_testing/function_maps.h"
#include "foothold_testing/npy_reader.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

using ::foothold::testing::CliRun;
using ::foothold::testing::ParseNpy;
using ::foothold::testing::RunCli;
using ::foothold::testing::ScratchPath;
namespace fs = std::filesystem;

// A tilted floor with a 10 cm riser at x = 1.5 m, and the 20 x 10 cells of [1.0, 1.2) x
// [0.5, 0.6) m left empty.
const std::string& RiserMap() {
  static const std::string path = [] {
    ElevationMap map =
        test::MapOfFunction([](double x, double y) { return 0.02 * y + (x >= 1.5 ? 0.1 : 0.0); });
    const GridGeometry& g = map.geometry();
    for (int j = 50; j < 60; ++j) {
      for (int i = 100; i < 120; ++i) map.mutable_moments()[g.Linear({i, j})] = CellMoments{};
    }
    const std::string p = ScratchPath("export_riser.map");
    SaveElevationMap(p, map);
    return p;
  }();
  return path;
}

std::string Q(const std::string& s) {
  return "'" + s + "'";
}

TEST(ExportCli, NpyLayersEqualTheMapBitForBit) {
  const std::string dir = ScratchPath("export_npy");
  const CliRun run = RunCli("export " + Q(RiserMap()) + " --out " + Q(dir) +
                            " --layers elevation,points,normal_z_2cm --format npy --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["layers"].size(), 3u);
  EXPECT_EQ(j["layers"][0]["nan_cells"], 200);  // the hole
  EXPECT_EQ(j["files"].size(), 4u);             // 3 .npy and layers.json
  EXPECT_FALSE(fs::exists(dir + "/elevation.png"));
  const ElevationMap map = LoadElevationMap(RiserMap());
  const GridGeometry& g = map.geometry();
  const auto elevation = ParseNpy(ReadWholeFile(dir + "/elevation.npy", "npy"));
  const auto points = ParseNpy(ReadWholeFile(dir + "/points.npy", "npy"));
  EXPECT_EQ(elevation.descr, "<f8");
  EXPECT_FALSE(elevation.fortran);
  EXPECT_EQ(elevation.rows, g.rows);
  EXPECT_EQ(elevation.cols, g.cols);
  ASSERT_EQ(elevation.data.size(), g.cell_count());
  for (int jj = 0; jj < g.rows; ++jj) {
    for (int i = 0; i < g.cols; ++i) {
      const double v = elevation.data[static_cast<std::size_t>(jj) * g.cols + i];  // [j, i]
      const auto z = map.elevation({i, jj});
      if (z) {
        ASSERT_EQ(std::memcmp(&v, &*z, sizeof(double)), 0) << i << "," << jj;
      } else {
        ASSERT_TRUE(std::isnan(v)) << i << "," << jj;
      }
      ASSERT_EQ(points.data[static_cast<std::size_t>(jj) * g.cols + i], map.point_count({i, jj}));
    }
  }
  // The normal of the tilted floor away from the riser and the hole: (0, -sin a, cos a).
  const auto nz = ParseNpy(ReadWholeFile(dir + "/normal_z_2cm.npy", "npy"));
  EXPECT_NEAR(nz.data[static_cast<std::size_t>(150) * g.cols + 50], 1.0 / std::hypot(1.0, 0.02),
              1e-9);
}

TEST(ExportCli, ElevationPngRoundTripsThroughMapWithinOneGreyStep) {
  const std::string dir = ScratchPath("export_png");
  const CliRun run =
      RunCli("export " + Q(RiserMap()) + " --out " + Q(dir) + " --layers elevation --format png");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("elevation [m]: "), std::string::npos) << run.out;
  const nlohmann::json index =
      nlohmann::json::parse(ReadWholeFile(dir + "/layers.json", "layers.json"));
  const nlohmann::json& e = index["layers"][0];
  const double step = e["png_step"];
  const GrayImage g = LoadGrayPng(dir + "/elevation.png");
  EXPECT_EQ(g.bit_depth, 16);
  const ElevationMap map = LoadElevationMap(RiserMap());
  EXPECT_EQ(g.width, map.cols());
  EXPECT_EQ(g.height, map.rows());
  // Back into a map with the recorded range and cell size: the same grid, heights within a step.
  char range[128];
  std::snprintf(range, sizeof(range), "%.17g,%.17g", e["png_height_range"][0].get<double>(),
                e["png_height_range"][1].get<double>());
  const std::string again = ScratchPath("export_again.map");
  const CliRun import = RunCli("map " + Q(dir + "/elevation.png") + " --resolution 0.01 --origin " +
                               "0,0 --height-range " + range + " -o " + Q(again));
  ASSERT_EQ(import.status, 0) << import.err;
  const ElevationMap back = LoadElevationMap(again);
  ASSERT_EQ(back.cols(), map.cols());
  ASSERT_EQ(back.rows(), map.rows());
  double worst = 0.0;
  for (int j = 0; j < map.rows(); ++j) {
    for (int i = 0; i < map.cols(); ++i) {
      const auto a = map.elevation({i, j}), b = back.elevation({i, j});
      ASSERT_EQ(a.has_value(), b.has_value()) << i << "," << j;
      if (a) worst = std::max(worst, std::abs(*a - *b));
    }
  }
  EXPECT_LE(worst, step);
  EXPECT_GT(step, 0.0);
}

TEST(ExportCli, PoseLayersNeedThePoseAndGiveCostsPerLeg) {
  const std::string dir = ScratchPath("export_pose");
  const CliRun run = RunCli("export " + Q(RiserMap()) + " --out " + Q(dir) +
                            " --center 1.2,1.0 --heading 0 --weights paper --format npy --json "
                            "--layers uphill_5cm,cost_LF,cost_RB");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  ASSERT_EQ(j["layers"].size(), 3u);
  EXPECT_EQ(j["layers"][1]["name"], "cost_LF");
  EXPECT_EQ(j["layers"][1]["unit"], "cost");
  EXPECT_TRUE(j["layers"][1]["min"].is_number());
  // Uphill on the floor tilted along +y, walking along +x: 90 degrees.
  const auto uphill = ParseNpy(ReadWholeFile(dir + "/uphill_5cm.npy", "npy"));
  EXPECT_NEAR(uphill.data[static_cast<std::size_t>(150) * 300 + 50], 90.0, 1e-6);
}

// The default weights are of the extended set (16 features): the cost layers are theirs, every
// layer is written and the index last (a cost of the paper's 11 features once stopped the export
// half-way with an internal error).
TEST(ExportCli, DefaultWeightsGiveEveryLayerAndTheIndex) {
  const std::string dir = ScratchPath("export_default_weights");
  fs::remove_all(dir);
  const CliRun run = RunCli("export " + Q(RiserMap()) + " --out " + Q(dir) +
                            " --center 1.2,1.0 --heading 0 --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  int costs = 0;
  for (const auto& layer : j["layers"]) {
    const std::string name = layer["name"].get<std::string>();
    if (name.rfind("cost_", 0) != 0) continue;
    ++costs;
    EXPECT_TRUE(layer["min"].is_number()) << name;
  }
  EXPECT_EQ(costs, 4);
  EXPECT_TRUE(fs::exists(dir + "/layers.json"));
  fs::remove_all(dir);
}

TEST(ExportCli, BadOptionsAndInputsExitWithTheirStatusAndWriteNothing) {
  const std::string file = ScratchPath("export_a_file");
  WriteFileAtomically(file, [](std::ostream& out) { out << "x"; });
  struct Case {
    std::string args;
    int status;
    std::string needle;
  };
  const std::string map = Q(RiserMap());
  const std::string dir = ScratchPath("export_never");
  const std::vector<Case> cases = {
      {map + " --layers elevation,height", 2,
       "--layers: unknown layer 'height'; the layers are elevation, source, filled, points, "
       "normal_x_2cm"},
      {map + " --layers elevation,elevation", 2, "'elevation' is named twice"},
      {map + " --layers cost_LF", 2, "--layers: 'cost_LF' depends on the walking direction"},
      {map + " --center 1,1", 2, "--center needs --heading"},
      {map + " --heading 10", 2, "--heading needs --center"},
      {map + " --weights paper", 2, "--weights needs --center and --heading"},
      {map + " --format tiff", 2, "--format: 'tiff' is not a layer file format"},
      {map + " --radii 0.02", 2, "--radii"},
      {map + " --center 9,9 --heading 0", 1, "--center (9,9) lies outside the map"},
      {Q(ScratchPath("missing.map")), 1, "missing.map"},
      {Q(file), 1, file},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const CliRun run = RunCli("export " + c.args + " --out " + Q(dir));
    EXPECT_EQ(run.status, c.status) << run.err;
    EXPECT_NE(run.err.find(c.needle), std::string::npos) << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_FALSE(fs::exists(dir));
  }
  const CliRun onto_file = RunCli("export " + map + " --out " + Q(file));
  EXPECT_EQ(onto_file.status, 2);
  EXPECT_NE(onto_file.err.find("--out '" + file + "' exists and is not a folder"),
            std::string::npos)
      << onto_file.err;
}

}  // namespace
}  // namespace foothold
