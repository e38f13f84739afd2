// Runs the built `foothold` program (FOOTHOLD_CLI) for `view` and the `select --png` figure and
// reads the PNGs back: sizes, and the colours at known cells of small analytic maps.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "foothold/output/color_map.h"
#include "foothold/output/image.h"
#include "foothold/output/plot_axes.h"
#include "foothold/perception/map_io.h"
#include "foothold_testing/cli_run.h"
#include "foothold_testing/function_maps.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

using ::foothold::testing::CliRun;
using ::foothold::testing::RunCli;
using ::foothold::testing::ScratchPath;

// A 20 cm step at x = 1.5 m over the 3 m x 2 m test floor (1 cm cells).
const std::string& StepMap() {
  static const std::string path = [] {
    const std::string p = ScratchPath("view_step.map");
    SaveElevationMap(p, test::MapOfFunction([](double x, double) { return x >= 1.5 ? 0.2 : 0.0; }));
    return p;
  }();
  return path;
}

// The flat test floor with the 20 x 10 cells of [1.0, 1.2) x [0.5, 0.6) m left empty.
constexpr int kHoleCells = 20 * 10;
ElevationMap HoleMapData() {
  ElevationMap map = test::MapOfFunction([](double, double) { return 0.0; });
  const GridGeometry& g = map.geometry();
  for (int j = 50; j < 60; ++j) {
    for (int i = 100; i < 120; ++i) map.mutable_moments()[g.Linear({i, j})] = CellMoments{};
  }
  return map;
}
const std::string& HoleMap() {
  static const std::string path = [] {
    const std::string p = ScratchPath("view_hole.map");
    SaveElevationMap(p, HoleMapData());
    return p;
  }();
  return path;
}

struct View {
  nlohmann::json json;
  Image image;
  PlotTransform transform;  // world -> PNG pixel, from the JSON's window and plot_area
};

View RunView(const std::string& map, const std::string& png, const std::string& extra) {
  const CliRun run = RunCli("view '" + map + "' --png '" + png + "' --json " + extra);
  EXPECT_EQ(run.status, 0) << run.err;
  View v;
  v.json = nlohmann::json::parse(run.out);
  v.image = Image::LoadPng(png);
  const auto& a = v.json["plot_area"];
  v.transform = PlotTransform({a["x"], a["y"], a["width"], a["height"]},
                              {v.json["window"]["x"][0], v.json["window"]["x"][1]},
                              {v.json["window"]["y"][0], v.json["window"]["y"][1]});
  return v;
}

Rgb At(const View& v, double x, double y) {
  const PixelPoint p = v.transform.ToPixel(x, y);
  return v.image.pixel(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
}

// Pixels of `color` whose eight neighbours have it too: the inside of an area filled with it,
// not the edge of an anti-aliased glyph or line that passes through it.
int CountSolidColor(const Image& image, Rgb color) {
  int n = 0;
  for (int y = 1; y + 1 < image.height(); ++y) {
    for (int x = 1; x + 1 < image.width(); ++x) {
      bool solid = true;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) solid = solid && image.pixel(x + dx, y + dy) == color;
      }
      n += solid;
    }
  }
  return n;
}

TEST(ViewCli, ElevationOfAStepTopAndFloorAtTheColourMapEnds) {
  const View v = RunView(StepMap(), ScratchPath("step.png"), "");
  const ElevationMap map = LoadElevationMap(StepMap());
  EXPECT_EQ(v.json["layer"], "elevation");
  EXPECT_EQ(v.json["unit"], "m");
  EXPECT_TRUE(v.json["radius"].is_null());
  const auto range = map.ElevationRange();
  EXPECT_DOUBLE_EQ(v.json["range"][0].get<double>(), range->first);
  EXPECT_DOUBLE_EQ(v.json["range"][1].get<double>(), range->second);
  EXPECT_EQ(v.json["cells"], 300 * 200);
  EXPECT_EQ(v.json["valid_cells"], map.valid_cell_count());
  EXPECT_EQ(v.json["invalid_cells"], 0);
  EXPECT_EQ(v.json["image"][0], v.image.width());
  EXPECT_EQ(v.json["image"][1], v.image.height());
  EXPECT_EQ(v.transform.area().width, 640);  // the longer side, 3 m
  EXPECT_EQ(v.transform.area().height, 427);
  EXPECT_EQ(At(v, 2.2, 1.0), ColorMap(1.0));  // top of the step
  EXPECT_EQ(At(v, 0.7, 1.0), ColorMap(0.0));  // floor
  EXPECT_NE(At(v, 2.2, 1.0), At(v, 0.7, 1.0));
}

TEST(ViewCli, ValidLayerShowsTheHoleInTheInvalidColour) {
  const View v = RunView(HoleMap(), ScratchPath("hole.png"), "--layer valid");
  EXPECT_EQ(v.json["layer"], "valid");
  EXPECT_TRUE(v.json["unit"].is_null());
  EXPECT_TRUE(v.json["range"].is_null());
  EXPECT_EQ(v.json["invalid_cells"], kHoleCells);
  EXPECT_EQ(v.json["valid_cells"], 300 * 200 - kHoleCells);
  EXPECT_EQ(At(v, 1.1, 0.55), kInvalidColor);
  const Rgb valid = At(v, 2.0, 1.5);
  EXPECT_NE(valid, kInvalidColor);
  EXPECT_EQ(At(v, 0.5, 0.5), valid);
}

TEST(ViewCli, SlopeOfARampIsItsAngleAndFlatNormalsAreBlue) {
  const std::string ramp = ScratchPath("view_ramp.map");
  SaveElevationMap(ramp, test::MapOfFunction([](double x, double) { return 0.1 * x; }));
  const View slope = RunView(ramp, ScratchPath("ramp.png"), "--layer slope --radius 0.05");
  const double expected = std::atan(0.1) * 180.0 / M_PI;  // 5.71 deg
  EXPECT_EQ(slope.json["unit"], "deg");
  EXPECT_DOUBLE_EQ(slope.json["radius"].get<double>(), 0.05);
  EXPECT_NEAR(slope.json["range"][0].get<double>(), expected, 1e-6);
  EXPECT_NEAR(slope.json["range"][1].get<double>(), expected, 1e-6);
  // Normal (0, 0, 1) as RGB (n + 1) / 2; the hole's cells and their neighbours have none.
  const View normal = RunView(HoleMap(), ScratchPath("normal.png"), "--layer normal");
  EXPECT_EQ(At(normal, 2.0, 1.5), (Rgb{128, 128, 255}));
  EXPECT_EQ(At(normal, 1.1, 0.55), kInvalidColor);
  EXPECT_GT(normal.json["invalid_cells"].get<int>(), 0);
}

TEST(ViewCli, ZoomDrawsOnlyTheWindow) {
  const View v = RunView(StepMap(), ScratchPath("zoom.png"), "--zoom 1.0,0.5,2.0,1.5");
  EXPECT_NEAR(v.json["window"]["x"][0].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(v.json["window"]["x"][1].get<double>(), 2.0, 1e-9);
  EXPECT_EQ(v.json["cells"], 100 * 100);
  EXPECT_EQ(v.transform.area().width, 640);
  EXPECT_EQ(v.transform.area().height, 640);
  EXPECT_EQ(At(v, 1.75, 1.0), ColorMap(1.0));
}

TEST(ViewCli, ErrorsExitWithTheirStatusAndWriteNothing) {
  const std::string png = ScratchPath("never.png");
  const CliRun layer = RunCli("view '" + StepMap() + "' --png '" + png + "' --layer height");
  EXPECT_EQ(layer.status, 2);
  EXPECT_NE(layer.err.find("unknown layer 'height'; the layers are elevation, valid, points, "
                           "normal, curvature, slope"),
            std::string::npos)
      << layer.err;
  const CliRun same = RunCli("view '" + StepMap() + "' --png '" + StepMap() + "'");
  EXPECT_EQ(same.status, 2);
  EXPECT_NE(same.err.find("is the input map file"), std::string::npos) << same.err;
  EXPECT_TRUE(LoadElevationMap(StepMap()).valid_cell_count() > 0);  // not overwritten
  const std::string bad = ScratchPath("bad.map");
  std::ofstream(bad) << "not a map\n";
  const CliRun load = RunCli("view '" + bad + "' --png '" + png + "'");
  EXPECT_EQ(load.status, 1);
  EXPECT_NE(load.err.find(bad), std::string::npos) << load.err;
  const CliRun radius = RunCli("view '" + StepMap() + "' --png '" + png + "' --radius 0.03");
  EXPECT_EQ(radius.status, 2);
  EXPECT_NE(radius.err.find("must be 0.02 or 0.05"), std::string::npos) << radius.err;
  const CliRun zoom = RunCli("view '" + StepMap() + "' --png '" + png + "' --zoom 5,5,6,6");
  EXPECT_EQ(zoom.status, 2);
  EXPECT_NE(zoom.err.find("misses the map"), std::string::npos) << zoom.err;
  EXPECT_FALSE(std::filesystem::exists(png));
}

// The selection figure's excluded cells: dark grey (55, 55, 55), never the cost ramp's 1.0.
constexpr Rgb kExcludedGrey{55, 55, 55};

TEST(SelectFigureCli, ExcludedCellsHaveTheirOwnColourNotTheCostOfOne) {
  // A hole under RF's default foothold (2.04, 0.855) with the body at (1.5, 1.15) facing +x:
  // its cells are excluded as invalid and drawn grey.
  const std::string hole = ScratchPath("select_hole.map");
  ElevationMap map = test::MapOfFunction([](double, double) { return 0.0; });
  const GridGeometry& g = map.geometry();
  for (int j = 80; j < 92; ++j) {
    for (int i = 198; i < 212; ++i) map.mutable_moments()[g.Linear({i, j})] = CellMoments{};
  }
  SaveElevationMap(hole, map);
  const std::string png = ScratchPath("select_hole.png");
  const CliRun run =
      RunCli("select '" + hole + "' --center 1.5,1.15 --heading 0 --json --png '" + png + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_GT(j["legs"]["RF"]["excluded"]["invalid"].get<int>(), 0);
  const Image image = Image::LoadPng(png);
  EXPECT_GT(CountSolidColor(image, kExcludedGrey), 300);
  // On the same flat map without the hole nothing is excluded and nothing is that grey.
  const std::string flat = ScratchPath("select_flat.map");
  SaveElevationMap(flat, test::MapOfFunction([](double, double) { return 0.0; }));
  const std::string flat_png = ScratchPath("select_flat.png");
  ASSERT_EQ(
      RunCli("select '" + flat + "' --center 1.5,1.15 --heading 0 --png '" + flat_png + "'").status,
      0);
  EXPECT_EQ(CountSolidColor(Image::LoadPng(flat_png), kExcludedGrey), 0);
}

TEST(SelectFigureCli, ARobotInTheMapCornerRendersItsFigure) {
  // The body 0.3 m from the map's corner: the regions and labels reach the edges.
  const std::string png = ScratchPath("select_corner.png");
  const CliRun run = RunCli("select '" + StepMap() +
                            "' --center 0.35,0.3 --heading 0 --full-map "
                            "--png '" +
                            png + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_GT(Image::LoadPng(png).width(), 640);
}

}  // namespace
}  // namespace foothold
