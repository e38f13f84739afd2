#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/mixed_pixels.h"
#include "foothold/simulation/tof_camera.h"
#include "foothold/simulation/tof_scan.h"
#include "foothold/simulation/world.h"
#include "foothold_testing/progress_recorder.h"

namespace foothold {
namespace {

TEST(TofCamera, DefaultsAreTheSr4000DataSheet) {
  const TofCameraParams p;
  EXPECT_EQ(p.width_px, 176);
  EXPECT_EQ(p.height_px, 144);
  EXPECT_EQ(p.pixel_count(), 25344);
  EXPECT_DOUBLE_EQ(p.hfov_deg, 43.6);
  EXPECT_DOUBLE_EQ(p.vfov_deg, 34.6);
  EXPECT_DOUBLE_EQ(p.min_range_m, 0.1);
  EXPECT_DOUBLE_EQ(p.max_range_m, 5.0);
  // The corner rays span the field of view exactly.
  const TofCamera cam(p);
  const Eigen::Vector3d left = cam.Ray_C(0, 72), right = cam.Ray_C(175, 72);
  const double half_pixel_x = 0.5 * 2.0 * std::tan(DegToRad(21.8)) / 176.0;
  EXPECT_NEAR(std::atan(-left.x() / left.z()), std::atan(std::tan(DegToRad(21.8)) - half_pixel_x),
              1e-12);
  EXPECT_NEAR(right.x() / right.z(), -left.x() / left.z(), 1e-12);
  EXPECT_GT(cam.Ray_C(88, 143).y(), 0.0);  // the last row looks down the image (y_C down)
}

TEST(TofCamera, DefaultMountSeesTheGroundAhead) {
  auto terrain = MakeFlatTerrain();
  World world(RobotModel::Paper(), *terrain);
  const TofCamera cam;
  world.SetBasePose(LevelBasePose(BodyPose2{{0.0, 1.5}, 0.0}, 0.62));
  const Eigen::Isometry3d X_W_C = world.BasePose() * cam.params().X_B_C();
  TofFrame frame;
  cam.Capture(world, X_W_C, TofNoiseOptions::None(), 1, &frame);
  ASSERT_EQ(frame.points_C.size(), 25344u);
  EXPECT_EQ(frame.dropped.total(), 0u);
  double xmin = 1e9, xmax = -1e9;
  for (const auto& p_C : frame.points_C) {
    const Eigen::Vector3d p_W = X_W_C * p_C;
    EXPECT_NEAR(p_W.z(), 0.0, 1e-9);
    xmin = std::min(xmin, p_W.x() - X_W_C.translation().x());
    xmax = std::max(xmax, p_W.x() - X_W_C.translation().x());
  }
  // Ground from ~0.55 m to ~2.4 m ahead of the camera (tof_camera.h).
  EXPECT_NEAR(xmin, 0.555, 0.01);
  EXPECT_NEAR(xmax, 2.38, 0.02);
}

TEST(TofCamera, OutOfRangeAndGrazingDropoutsAreCounted) {
  auto terrain = MakeFlatTerrain();
  World world(RobotModel::Paper(), *terrain);
  TofCameraParams p;
  // 5 deg down: the top rows look above the horizon, the middle ones meet the floor beyond 5 m,
  // and rays less than 10 deg below the horizon meet it at more than 80 deg incidence.
  p.pitch_down_deg = 5.0;
  const TofCamera cam(p);
  world.SetBasePose(LevelBasePose(BodyPose2{{0.0, 1.5}, 0.0}, 0.62));
  const Eigen::Isometry3d X_W_C = world.BasePose() * p.X_B_C();
  TofFrame clean, dropped;
  cam.Capture(world, X_W_C, TofNoiseOptions::None(), 1, &clean);
  TofNoiseOptions grazing;
  grazing.grazing_dropout = true;
  cam.Capture(world, X_W_C, grazing, 1, &dropped);
  // Rays above the horizon meet nothing; rays below hit the floor, far ones beyond 5 m.
  EXPECT_GT(clean.dropped.no_return, 0u);
  EXPECT_GT(clean.dropped.out_of_range, 0u);
  EXPECT_EQ(clean.dropped.grazing, 0u);
  EXPECT_GT(dropped.dropped.grazing, 0u);
  EXPECT_EQ(clean.dropped.total() + clean.points_C.size(), 25344u);
  EXPECT_EQ(dropped.dropped.total() + dropped.points_C.size(), 25344u);
  for (std::size_t k = 0; k < dropped.status.size(); ++k) {
    if (dropped.status[k] == TofPixel::kGrazing) {
      EXPECT_GT(dropped.incidence_deg[k], 80.0);
      // The floor's incidence angle is 90 deg minus the ray's depression.
      EXPECT_EQ(clean.status[k], TofPixel::kValid);
    } else if (dropped.status[k] == TofPixel::kValid) {
      EXPECT_LE(dropped.incidence_deg[k], 80.0);
    }
  }
}

TEST(TofNoise, ParsesCommaLists) {
  EXPECT_EQ(TofNoiseOptions::Parse("none", "--noise").EnabledList(), "none");
  EXPECT_EQ(TofNoiseOptions::Parse("range,mixed", "--noise").EnabledList(), "range,mixed");
  EXPECT_EQ(TofNoiseOptions::Parse("all", "--noise").EnabledList(), "range,mixed,dropout");
  EXPECT_EQ(TofNoiseOptions::Parse("dropout", "--noise").EnabledList(), "dropout");
  try {
    TofNoiseOptions::Parse("range,speckle", "--noise");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--noise"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("speckle"), std::string::npos);
  }
  EXPECT_THROW(TofNoiseOptions::Parse("", "--noise"), InputError);
  EXPECT_THROW(TofNoiseOptions::Parse("range,", "--noise"), InputError);
}

TofScanResult Scan(const Terrain& terrain, const TofScanOptions& options, int frames) {
  const RobotModel model = RobotModel::Paper();
  World world(model, terrain);
  return ScanWithTof(world, DefaultScanPath(terrain, model, options.camera, frames), options);
}

TEST(TofScan, ProgressCountsEveryFrame) {
  auto terrain = MakeFlatTerrain(0.0);
  TofScanOptions options;
  options.noise = TofNoiseOptions::None();
  const TofScanResult plain = Scan(*terrain, options, 3);
  ::foothold::testing::ProgressRecorder recorder;
  options.progress = recorder.Callback();
  const TofScanResult scan = Scan(*terrain, options, 3);
  EXPECT_EQ(recorder.Stages(), std::vector<std::string>{"scanning"});
  recorder.ExpectCountsUpTo("scanning", 3);
  EXPECT_EQ(scan.cloud.points, plain.cloud.points);
}

TEST(TofScan, FlatFloorMapsToItsHeightWithinTheNoise) {
  const double z_floor = 0.20;
  auto terrain = MakeFlatTerrain(z_floor);
  TofScanOptions options;
  options.noise.range_noise = true;
  const TofScanResult scan = Scan(*terrain, options, 10);
  ASSERT_GT(scan.cloud.size(), 200000u);
  MapOptions map_options;
  map_options.origin = Eigen::Vector2d(0.0, 0.0);
  const MapBuildResult built = BuildElevationMap(scan.cloud, map_options);
  const ElevationMap& map = built.map;
  // The largest sigma on the ground: the far image corner, about 2.7 m from the camera.
  const double sigma_max =
      options.noise.range_sigma0_m + options.noise.range_sigma2_per_m * 2.7 * 2.7;
  double sum_sq = 0.0, worst = 0.0;
  std::size_t cells = 0;
  for (int j = 0; j < map.rows(); ++j) {
    for (int i = 0; i < map.cols(); ++i) {
      const auto g = map.elevation({i, j});
      if (!g) continue;
      const double err = *g - z_floor;
      sum_sq += err * err;
      worst = std::max(worst, std::abs(err));
      ++cells;
    }
  }
  const double rms = std::sqrt(sum_sq / cells);
  std::printf("flat: %zu points, %zu cells, cell rms %.4f m, worst %.4f m, sigma_max %.4f m\n",
              scan.cloud.size(), cells, rms, worst, sigma_max);
  EXPECT_GT(cells, 50000u);
  EXPECT_LT(rms, sigma_max);          // a cell's mean of several points beats one point's sigma
  EXPECT_LT(worst, 5.0 * sigma_max);  // no cell is off by more than 5 sigma of a single point
  EXPECT_EQ(scan.mixed, 0u);
}

TEST(TofScan, NoNoiseGivesExactPoints) {
  auto terrain = MakeStepTerrain();
  const TofScanResult scan = Scan(*terrain, TofScanOptions{}, 5);
  ASSERT_GT(scan.cloud.size(), 100000u);
  double worst = 0.0;
  std::size_t riser = 0;
  for (const auto& p : scan.cloud.points) {
    const double h = terrain->HeightAt(p.x(), p.y());
    // Points on the step's vertical faces lie below the top; all others on the surface.
    if (std::abs(p.x() - 1.85) < 1e-9 || std::abs(p.x() - 2.15) < 1e-9) {
      ++riser;
      EXPECT_LE(p.z(), 0.1 + 1e-9);
      continue;
    }
    worst = std::max(worst, std::abs(p.z() - h));
  }
  EXPECT_GT(riser, 0u);
  EXPECT_LT(worst, 1e-9);
}

bool NearStepEdge(const Eigen::Vector3d& p_W, double reach_m) {
  // The default step: x in [1.85, 2.15], y in [0.5, 2.5].
  const double dx = std::max({1.85 - p_W.x(), 0.0, p_W.x() - 2.15});
  const double dy = std::max({0.5 - p_W.y(), 0.0, p_W.y() - 2.5});
  const bool inside = dx == 0.0 && dy == 0.0;
  const double to_boundary =
      inside ? std::min({p_W.x() - 1.85, 2.15 - p_W.x(), p_W.y() - 0.5, 2.5 - p_W.y()})
             : std::hypot(dx, dy);
  return to_boundary <= reach_m;
}

TEST(TofScan, MixedPixelsOnlyNearEdgesAndOnlyWhenEnabled) {
  auto step = MakeStepTerrain();
  auto flat = MakeFlatTerrain();
  const RobotModel model = RobotModel::Paper();
  TofScanOptions off, on;
  on.noise.mixed_pixels = true;
  World world(model, *step);
  const auto path = DefaultScanPath(*step, model, on.camera, 20);
  EXPECT_EQ(ScanWithTof(world, path, off).mixed, 0u);

  // Frame by frame: mixed pixels sit at a range jump and their points near the step's edges.
  const TofCamera cam(on.camera);
  TofFrame frame;
  std::size_t mixed = 0;
  for (std::size_t k = 0; k < path.size(); ++k) {
    world.SetBasePose(path[k]);
    const Eigen::Isometry3d X_W_C = world.BasePose() * on.camera.X_B_C();
    cam.Capture(world, X_W_C, on.noise, 100 + k, &frame);
    for (std::size_t n = 0; n < frame.points_C.size(); ++n) {
      const int pixel = frame.point_pixel[n];
      if (frame.status[pixel] != TofPixel::kMixed) continue;
      ++mixed;
      const Eigen::Vector3d p_W = X_W_C * frame.points_C[n];
      // The occlusion shadow behind the 10 cm step, seen from 0.67 m up and at most ~2.6 m away,
      // is at most 0.1 * 2.6 / 0.57 = 0.46 m long.
      EXPECT_TRUE(NearStepEdge(p_W, 0.5)) << p_W.transpose();
      const int u = pixel % frame.width_px, v = pixel / frame.width_px;
      double jump = 0.0;
      for (const auto& [du, dv] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
        const int uu = u + du, vv = v + dv;
        if (uu < 0 || vv < 0 || uu >= frame.width_px || vv >= frame.height_px) continue;
        const double rn = frame.clean_range_m[vv * frame.width_px + uu];
        if (!std::isnan(rn)) jump = std::max(jump, std::abs(rn - frame.clean_range_m[pixel]));
      }
      EXPECT_GT(jump, on.noise.mixed_jump_m);
      // A mixed point lies between its own surface and the other one, never in front of both.
      EXPECT_LE(frame.range_m[pixel], frame.clean_range_m[pixel] + jump + 1e-12);
    }
  }
  EXPECT_GT(mixed, 100u);
  // A flat floor has no depth discontinuity, so no mixed pixel even when enabled.
  EXPECT_EQ(Scan(*flat, on, 10).mixed, 0u);
}

// True when the mixed pixel's point lies more than `gap_m` in range from its own surface and from
// the surface across its largest range jump (a 4-neighbour's clean range).
bool FloatsAwayFromBothSurfaces(const TofFrame& frame, int pixel, double gap_m) {
  const int u = pixel % frame.width_px, v = pixel / frame.width_px;
  const double own = frame.clean_range_m[pixel];
  double other = own;
  for (const auto& [du, dv] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
    const int uu = u + du, vv = v + dv;
    if (uu < 0 || vv < 0 || uu >= frame.width_px || vv >= frame.height_px) continue;
    const double rn = frame.clean_range_m[vv * frame.width_px + uu];
    if (!std::isnan(rn) && std::abs(rn - own) > std::abs(other - own)) other = rn;
  }
  const double r = frame.range_m[pixel];
  return std::abs(r - own) > gap_m && std::abs(r - other) > gap_m;
}

// The mixed-pixel filter (FindMixedPixels) against the camera's own record of which pixels it
// made mixed: on the step with every noise model, it finds most of those that float more than
// 2 cm from both surfaces (those nearer one surface stand on it, within the map's cells) and
// removes almost no point of a surface; on the flat floor it removes almost nothing.
TEST(TofScan, TheMixedPixelFilterFindsTheCamerasMixedPixels) {
  auto step = MakeStepTerrain();
  auto flat = MakeFlatTerrain();
  const RobotModel model = RobotModel::Paper();
  TofScanOptions on;
  on.noise = TofNoiseOptions::All();
  const TofCamera cam(on.camera);
  struct Counts {
    std::size_t mixed{0}, mixed_found{0}, surface{0}, surface_removed{0};
  };
  const auto count = [&](const Terrain& terrain) {
    World world(model, terrain);
    const auto path = DefaultScanPath(terrain, model, on.camera, 20);
    TofFrame frame;
    Counts c;
    for (std::size_t k = 0; k < path.size(); ++k) {
      world.SetBasePose(path[k]);
      cam.Capture(world, world.BasePose() * on.camera.X_B_C(), on.noise, 100 + k, &frame);
      const OrganizedPoints organized{frame.width_px, frame.height_px, frame.points_C,
                                      frame.point_pixel};
      const std::vector<bool> found = FindMixedPixels(organized, {});
      for (std::size_t n = 0; n < found.size(); ++n) {
        const int pixel = frame.point_pixel[n];
        const bool is_mixed = frame.status[pixel] == TofPixel::kMixed;
        if (!is_mixed) {
          ++c.surface;
          if (found[n]) ++c.surface_removed;
        } else if (FloatsAwayFromBothSurfaces(frame, pixel, 0.02)) {
          ++c.mixed;
          if (found[n]) ++c.mixed_found;
        }
      }
    }
    return c;
  };
  const Counts s = count(*step);
  std::printf("mixed found %zu of %zu; surface removed %zu of %zu\n", s.mixed_found, s.mixed,
              s.surface_removed, s.surface);
  ASSERT_GT(s.mixed, 100u);
  EXPECT_GT(static_cast<double>(s.mixed_found), 0.7 * static_cast<double>(s.mixed))
      << s.mixed_found << " of " << s.mixed;
  EXPECT_LT(static_cast<double>(s.surface_removed), 0.002 * static_cast<double>(s.surface))
      << s.surface_removed << " of " << s.surface;
  const Counts f = count(*flat);
  EXPECT_EQ(f.mixed, 0u);
  EXPECT_LT(static_cast<double>(f.surface_removed), 0.002 * static_cast<double>(f.surface))
      << f.surface_removed << " of " << f.surface;
}

TEST(TofScan, SameSeedSameCloudBitForBit) {
  auto terrain = MakeTrainingTerrain(7);  // many block edges: mixed pixels and dropouts
  TofScanOptions options;
  options.noise = TofNoiseOptions::All();
  options.seed = 99;
  options.pose_sigma_m = 0.005;
  options.pose_sigma_deg = 0.2;
  const TofScanResult a = Scan(*terrain, options, 4);
  const TofScanResult b = Scan(*terrain, options, 4);
  ASSERT_EQ(a.cloud.size(), b.cloud.size());
  ASSERT_GT(a.cloud.size(), 0u);
  EXPECT_GT(a.mixed, 0u);
  EXPECT_EQ(std::memcmp(a.cloud.points.data(), b.cloud.points.data(),
                        a.cloud.size() * sizeof(Eigen::Vector3d)),
            0);
  EXPECT_EQ(a.dropped.total(), b.dropped.total());
  EXPECT_EQ(a.mixed, b.mixed);
  options.seed = 100;
  const TofScanResult c = Scan(*terrain, options, 4);
  EXPECT_TRUE(c.cloud.size() != a.cloud.size() ||
              std::memcmp(a.cloud.points.data(), c.cloud.points.data(),
                          a.cloud.size() * sizeof(Eigen::Vector3d)) != 0);
}

TEST(TofScan, PoseErrorShiftsFramesRigidly) {
  auto terrain = MakeFlatTerrain();
  TofScanOptions options;
  options.pose_sigma_m = 0.01;
  const TofScanResult scan = Scan(*terrain, options, 1);
  ASSERT_GT(scan.cloud.size(), 1000u);
  // A pure translation error moves the whole floor of the single frame by the same dz.
  const double dz = scan.cloud.points.front().z();
  EXPECT_GT(std::abs(dz), 1e-6);
  for (const auto& p : scan.cloud.points) EXPECT_NEAR(p.z(), dz, 1e-9);
}

TEST(TofScan, StepEdgesAreWhereTheSceneHasThem) {
  auto terrain = MakeStepTerrain();  // front edge x = 1.85, back edge x = 2.15, 0.1 m high
  TofScanOptions options;
  options.noise.range_noise = true;
  const TofScanResult scan = Scan(*terrain, options, 20);
  MapOptions map_options;
  map_options.origin = Eigen::Vector2d(0.0, 0.0);
  const ElevationMap map = BuildElevationMap(scan.cloud, map_options).map;
  int rows_checked = 0;
  for (int j = 130; j < 170; ++j) {  // y from 1.30 to 1.70 m, the middle of the path
    int first_high = -1, last_high = -1;
    for (int i = 150; i < 250 && i < map.cols(); ++i) {
      const auto g = map.elevation({i, j});
      if (g && *g > 0.05) {
        if (first_high < 0) first_high = i;
        last_high = i;
      }
    }
    ASSERT_GE(first_high, 0) << "row " << j;
    const double front_x = map.geometry().CellCenter({first_high, j}).x() - 0.005;
    const double back_x = map.geometry().CellCenter({last_high, j}).x() + 0.005;
    EXPECT_NEAR(front_x, 1.85, 0.01 + 1e-9) << "row " << j;
    EXPECT_NEAR(back_x, 2.15, 0.01 + 1e-9) << "row " << j;
    ++rows_checked;
  }
  EXPECT_EQ(rows_checked, 40);
}

TEST(TofScan, DefaultPathCoversTheExtent) {
  auto terrain = MakeFlatTerrain();
  const RobotModel model = RobotModel::Paper();
  const TofCameraParams camera;
  const auto path = DefaultScanPath(*terrain, model, camera);  // one lane
  ASSERT_GT(path.size(), 30u);
  const double spacing = path[1].translation().x() - path[0].translation().x();
  EXPECT_NEAR(spacing, 0.1, 0.005);  // one frame about every 0.1 m
  // The run ends when the extent's far end (x = 3 m) is at the image's nearest ground row,
  // 0.555 m ahead of the camera and 0.555 + 0.55 m ahead of the body centre.
  EXPECT_NEAR(path.back().translation().x() + 0.5 * spacing, 3.0 - 1.105, 0.005);
  // It starts when x = 0 is where the image is widest (95 %), about 2 m ahead of the camera.
  const double start = path.front().translation().x() - 0.5 * spacing;
  EXPECT_LT(start, -2.0);
  EXPECT_GT(start, -2.93);
  for (const auto& X : path) {
    EXPECT_NEAR(X.translation().z(), 0.62, 1e-12);
    EXPECT_NEAR(X.translation().y(), 1.5, 1e-12);
  }
  TofCameraParams up = camera;
  up.pitch_down_deg = -30.0;
  EXPECT_THROW(DefaultScanPath(*terrain, model, up), InputError);
}

TEST(TofScan, ScansAboveTheRayLimitAreRefusedBeforeAllocating) {
  auto terrain = MakeFlatTerrain();
  const RobotModel model = RobotModel::Paper();
  const TofCameraParams camera;
  EXPECT_EQ(DefaultScanFrames(*terrain, model, camera, 2), 45);
  EXPECT_EQ(DefaultScanPath(*terrain, model, camera, 500, 2).size(), 1000u);  // at the limit
  // 2e9 frames would reserve 2e9 poses and 5e13 points.
  for (const auto& [frames, lanes] : {std::pair{2000000000, 1}, {501, 2}, {1, 1001}}) {
    try {
      DefaultScanPath(*terrain, model, camera, frames, lanes);
      ADD_FAILURE() << frames << " x " << lanes;
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("limit of 25344000 rays per scan (1000 frames"),
                std::string::npos)
          << e.what();
    }
  }
  World world(model, *terrain);
  const std::vector<Eigen::Isometry3d> path(1001, Eigen::Isometry3d::Identity());
  EXPECT_THROW(ScanWithTof(world, path, TofScanOptions{}), UsageError);
  TofCameraParams big = camera;
  big.width_px = 10000;
  big.height_px = 10000;  // 1e8 rays a frame: one frame is already too many
  EXPECT_THROW(DefaultScanPath(*terrain, model, big, 1, 1), UsageError);
}

TEST(TofScan, AutomaticLanesCoverTheWholeScene) {
  auto terrain = MakeFlatTerrain();  // 3 m x 3 m
  const RobotModel model = RobotModel::Paper();
  TofScanOptions options;
  EXPECT_EQ(DefaultScanLanes(*terrain, model, options.camera), 2);
  const auto path = DefaultScanPath(*terrain, model, options.camera, 0, 0);
  ASSERT_EQ(path.size(), 90u);
  EXPECT_NEAR(path.front().translation().y(), 0.75, 1e-12);
  EXPECT_NEAR(path.back().translation().y(), 2.25, 1e-12);
  World world(model, *terrain);
  const TofScanResult scan = ScanWithTof(world, path, options);
  MapOptions map_options;
  map_options.origin = Eigen::Vector2d(0.0, 0.0);
  map_options.crop = std::array<double, 6>{0.0, 3.0, 0.0, 3.0, -1.0, 1.0};
  const ElevationMap map = BuildElevationMap(scan.cloud, map_options).map;
  std::size_t valid = 0;
  for (int j = 0; j < 300; ++j) {
    for (int i = 0; i < 300; ++i) valid += map.geometry().Contains({i, j}) && map.valid({i, j});
  }
  EXPECT_GT(valid, 0.99 * 300 * 300) << valid;
}

}  // namespace
}  // namespace foothold
