// Many frames registered at once (foothold/perception/graph_registration.h) on a simulated scan
// of the step scene: the map of the graph's poses against the map of the true poses
// (docs/LOCALISATION.md, "Many frames at once").
#include "foothold/perception/graph_registration.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "foothold/perception/elevation_map.h"
#include "foothold/perception/frame_registration.h"
#include "foothold/perception/map_comparison.h"
#include "foothold/robot/robot_model.h"
#include "foothold/simulation/tof_camera.h"
#include "foothold/simulation/tof_scan.h"
#include "foothold/simulation/world.h"
#include "foothold/terrain/terrain.h"

namespace foothold {
namespace {

using Poses = std::vector<Eigen::Isometry3d>;

// The frames of `foothold scan --scene step --pose-sigma 0.05 --pose-sigma-deg 3 --seed S`: the
// default path (two lanes of 55 frames), every noise model on, the initial poses off by 5 cm and
// 3 deg per axis (frame 0 exact).
struct Scan {
  std::vector<std::vector<Eigen::Vector3d>> points_C;
  Poses truth, initial;
};

Scan StepScan(std::uint64_t seed) {
  const auto terrain = MakeStepTerrain();
  const RobotModel robot = RobotModel::Paper();
  World world(robot, *terrain);
  TofScanOptions options;
  options.noise = TofNoiseOptions::All();
  options.seed = seed;
  options.pose_sigma_m = 0.05;
  options.pose_sigma_deg = 3.0;
  const int lanes = DefaultScanLanes(*terrain, robot, options.camera);
  Scan out;
  ScanFrames(world, DefaultScanPath(*terrain, robot, options.camera, 0, lanes), options,
             [&](std::size_t k, const TofFrame& frame, const Eigen::Isometry3d& X,
                 const Eigen::Isometry3d& X_perturbed) {
               out.points_C.push_back(frame.points_C);
               out.truth.push_back(X);
               out.initial.push_back(k == 0 ? X : X_perturbed);
             });
  return out;
}

// The map (2 cm cells from (-0.5, -0.5), as `foothold map --resolution 0.02 --origin -0.5,-0.5`)
// of the frames `placed` at the poses X.
ElevationMap MapAt(const Scan& scan, const Poses& X, const std::vector<bool>& placed) {
  PointCloud cloud;
  for (std::size_t k = 0; k < X.size(); ++k) {
    if (!placed[k]) continue;
    for (const Eigen::Vector3d& p : scan.points_C[k]) cloud.points.push_back(X[k] * p);
  }
  MapOptions options;
  options.resolution_m = 0.02;
  options.origin = Eigen::Vector2d(-0.5, -0.5);
  return BuildElevationMap(cloud, options, "the frames").map;
}

// The far end of the scan: the end of the second lane, beyond the scene's 4 m (seen only by the
// last frames) and on the second lane's side of the lanes' boundary at y = 1.5 m.
MapComparisonOptions FarEnd() {
  MapComparisonOptions o;
  o.region = Eigen::Vector4d(4.0, 10.0, 1.5, 10.0);
  return o;
}

struct Verdict {
  double agreement, coverage, far_mean_m;
};

Verdict Judge(const char* name, const ElevationMap& truth, const ElevationMap& map, double s) {
  const MapComparison all = CompareElevationMaps(truth, map);
  const MapComparison far = CompareElevationMaps(truth, map, FarEnd());
  std::printf(
      "%s: %.1f %% of %zu shared cells within 2 cm, coverage %.1f %%, far end mean %+.4f m"
      " (%zu cells), %.1f s\n",
      name, 100.0 * all.agreement(), all.shared_cells, 100.0 * all.coverage(), far.mean_error_m,
      far.shared_cells, s);
  return {all.agreement(), all.coverage(), far.mean_error_m};
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// The target of docs/LOCALISATION.md: from 5 cm and 3 deg of initial error, the graph's map
// agrees with the true poses' map within 2 cm in at least 95 % of the cells they share, its far
// end's mean height error is within 1 cm, and it covers at least 90 % of the true map's cells.
// The frames registered one after another (FrameRegistrar) on the same scan miss it.
TEST(GraphRegistration, StepSceneMapMatchesTheTruePosesMap) {
  const Scan scan = StepScan(21);
  ASSERT_EQ(scan.truth.size(), 110u);
  const ElevationMap truth = MapAt(scan, scan.truth, std::vector<bool>(scan.truth.size(), true));

  auto start = std::chrono::steady_clock::now();
  const GraphRegistrationResult g = RegisterFramesAsGraph(scan.points_C, scan.initial, {});
  const double graph_s = Seconds(start);
  Poses X;
  std::vector<bool> placed;
  for (const GraphFrame& f : g.frames) {
    X.push_back(f.X_W_C);
    placed.push_back(f.status == GraphFrameStatus::kMapFrame ||
                     f.status == GraphFrameStatus::kRegistered);
  }
  std::printf(
      "graph: %d keyframes, %d edges (%d rejected, %d inconsistent); %d frames registered, "
      "%d rejected, %d isolated\n",
      g.keyframes, g.edges, g.edges_rejected, g.edges_inconsistent, g.registered, g.rejected,
      g.isolated);
  const Verdict graph = Judge("graph", truth, MapAt(scan, X, placed), graph_s);
  EXPECT_GE(graph.agreement, 0.95);
  EXPECT_GE(graph.coverage, 0.90);
  EXPECT_LE(std::abs(graph.far_mean_m), 0.01);
  EXPECT_EQ(g.registered + g.rejected + g.isolated + 1, 110);
  EXPECT_TRUE(X[0].isApprox(scan.initial[0], 1e-12)) << "frame 0 defines the map frame";

  start = std::chrono::steady_clock::now();
  FrameRegistrar chain;
  Poses Xc;
  std::vector<bool> accepted;
  for (std::size_t k = 0; k < scan.truth.size(); ++k) {
    const RegistrationResult r = chain.Add(scan.points_C[k], scan.initial[k]);
    Xc.push_back(r.X_W_C);
    accepted.push_back(r.accepted);
  }
  const Verdict one_by_one = Judge("chain", truth, MapAt(scan, Xc, accepted), Seconds(start));
  EXPECT_LT(one_by_one.agreement, 0.95) << "the scan no longer shows what the graph corrects";
}

}  // namespace
}  // namespace foothold
