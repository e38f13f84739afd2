// Per-frame mapping of simulated TOF frames of the step (foothold/perception/incremental_map.h):
// frame after frame, the incrementally updated features equal the full recomputation bit for
// bit.
#include <gtest/gtest.h>

#include <set>
#include <sstream>
#include <vector>

#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/perception/incremental_map.h"
#include "foothold/robot/robot_model.h"
#include "foothold/simulation/tof_camera.h"
#include "foothold/simulation/tof_scan.h"
#include "foothold/simulation/world.h"
#include "foothold/terrain/terrain.h"
#include "foothold_testing/feature_bits.h"

namespace foothold {
namespace {

// The first `count` frames of the default scan path over the step (8 poses a lane), every noise
// model on, in the world frame.
std::vector<std::vector<Eigen::Vector3d>> StepFrames(int count) {
  const auto terrain = MakeStepTerrain();
  const RobotModel robot = RobotModel::Paper();
  World world(robot, *terrain);
  const TofCameraParams params;
  const TofCamera camera(params);
  const auto path = DefaultScanPath(*terrain, robot, params, 8);
  std::vector<std::vector<Eigen::Vector3d>> out;
  TofFrame frame;
  for (int k = 0; k < count; ++k) {
    world.SetBasePose(path[static_cast<std::size_t>(k)]);
    const Eigen::Isometry3d X_W_C = world.BasePose() * params.X_B_C();
    camera.Capture(world, X_W_C, TofNoiseOptions::All(), static_cast<std::uint64_t>(k) + 1, &frame);
    auto& points = out.emplace_back();
    for (const Eigen::Vector3d& p : frame.points_C) points.push_back(X_W_C * p);
  }
  return out;
}

TEST(IncrementalMapTof, StepFramesEqualTheFullRecomputation) {
  GridGeometry g;  // 4 m x 2.5 m at 1 cm: the frames reach beyond it, so some points are off grid
  g.origin = {0.0, 0.25};
  g.cols = 400;
  g.rows = 250;
  IncrementalMap inc(ElevationMap(g, -0.05), {}, 1);
  ElevationMap rebuilt(g, -0.05);  // the same points, one by one, on the same grid
  std::size_t off_grid = 0;
  const auto frames = StepFrames(6);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    std::ostringstream label;
    label << "frame " << f;
    std::set<std::size_t> touched;
    std::size_t frame_off = 0;
    for (const auto& p : frames[f]) {
      if (rebuilt.AddPoint(p)) {
        touched.insert(g.Linear(*g.CellAt(p.head<2>())));
      } else {
        ++frame_off;
      }
    }
    off_grid += frame_off;
    const AddPointsStats s = inc.AddPoints(frames[f]);
    EXPECT_EQ(s.points_in, frames[f].size()) << label.str();
    EXPECT_EQ(s.off_grid, frame_off) << label.str();
    EXPECT_EQ(s.non_finite, 0u) << label.str();
    EXPECT_GT(s.added, 0u) << label.str();
    EXPECT_EQ(inc.UpdateFeatures(), test::CellsToRecompute(g, {}, touched).size()) << label.str();
    EXPECT_EQ(test::CountBitDifferences(inc.features(), ComputeFeatureMapFast(inc.map(), {}, 2),
                                        label.str()),
              0u);
  }
  EXPECT_GT(off_grid, 0u);
  EXPECT_EQ(inc.totals().off_grid, off_grid);
  EXPECT_GT(inc.totals().added, 50000u);
  // The sums are those of the rebuilt map, so are its features.
  EXPECT_EQ(
      test::CountBitDifferences(inc.features(), ComputeFeatureMapFast(rebuilt, {}, 1), "rebuilt"),
      0u);
  EXPECT_GT(inc.features().valid_count(1), g.cell_count() / 2);
}

}  // namespace
}  // namespace foothold
