#include "foothold/simulation/terrain_mjcf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "foothold/simulation/world.h"

namespace foothold {
namespace {

// Height of the terrain under (x, y) seen by a vertical ray from 5 m above.
double RayHeight(const World& world, double x, double y, TerrainRayHit* hit_out = nullptr) {
  const double z0 = 5.0;
  const auto hit = world.CastTerrainRay({x, y, z0}, {0.0, 0.0, -1.0});
  EXPECT_TRUE(hit.has_value()) << x << ", " << y;
  if (!hit) return std::nan("");
  if (hit_out != nullptr) *hit_out = *hit;
  return z0 - hit->distance_m;
}

// The worst |ray height - HeightAt| over `n` uniform random points of the extent.
double WorstRayError(const World& world, const Terrain& terrain, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Eigen::Vector4d e = terrain.extent();
  std::uniform_real_distribution<double> ux(e[0], e[1]), uy(e[2], e[3]);
  double worst = 0.0;
  for (int k = 0; k < n; ++k) {
    const double x = ux(rng), y = uy(rng);
    worst = std::max(worst, std::abs(RayHeight(world, x, y) - terrain.HeightAt(x, y)));
  }
  return worst;
}

TEST(TerrainMjcf, FlatBecomesAPlaneAtItsHeight) {
  auto terrain = MakeFlatTerrain(0.25);
  World world(RobotModel::Paper(), *terrain);
  EXPECT_EQ(world.terrain_mjcf().kind, "plane");
  EXPECT_LT(WorstRayError(world, *terrain, 500, 1), 1e-3);
  TerrainRayHit hit;
  EXPECT_NEAR(RayHeight(world, 1.0, 2.0, &hit), 0.25, 1e-12);
  EXPECT_NEAR(hit.normal_W.z(), 1.0, 1e-12);
}

TEST(TerrainMjcf, StepAndTrainingBlocksBecomeBoxes) {
  for (const char* name : {"step", "steps"}) {
    auto terrain = MakeTerrainByName(name, 7);
    World world(RobotModel::Paper(), *terrain);
    EXPECT_EQ(world.terrain_mjcf().kind, "boxes") << name;
    EXPECT_EQ(world.terrain_mjcf().geom_count, 1 + static_cast<int>(terrain->boxes().size()));
    const double worst = WorstRayError(world, *terrain, 3000, 2);
    std::printf("%s: worst box height error %.3g m\n", name, worst);
    EXPECT_LT(worst, 1e-3) << name;
  }
}

TEST(TerrainMjcf, StepTopAndFaceNormals) {
  auto terrain = MakeStepTerrain();  // centre (2, 1.5), 0.3 deep along x, 0.1 high
  World world(RobotModel::Paper(), *terrain);
  TerrainRayHit hit;
  EXPECT_NEAR(RayHeight(world, 2.0, 1.5, &hit), 0.10, 1e-12);
  EXPECT_NEAR(hit.normal_W.z(), 1.0, 1e-12);
  // A horizontal ray along +x at 5 cm height meets the front face at x = 1.85, normal -x.
  const auto front = world.CastTerrainRay({1.0, 1.5, 0.05}, {1.0, 0.0, 0.0});
  ASSERT_TRUE(front.has_value());
  EXPECT_NEAR(front->p_W.x(), 1.85, 1e-12);
  EXPECT_NEAR(front->normal_W.x(), -1.0, 1e-12);
}

// The piecewise-linear surface MuJoCo builds from the samples (two triangles per grid square,
// split along the (c, r)-(c+1, r+1) diagonal), evaluated from the analytic heights directly.
double HfieldInterpolant(const Terrain& terrain, const TerrainMjcf& t, double x, double y) {
  const double dx = (t.hfield_x1 - t.hfield_x0) / (t.hfield_ncol - 1);
  const double dy = (t.hfield_y1 - t.hfield_y0) / (t.hfield_nrow - 1);
  const double gx = (x - t.hfield_x0) / dx, gy = (y - t.hfield_y0) / dy;
  const int c = static_cast<int>(std::floor(gx)), r = static_cast<int>(std::floor(gy));
  const double fx = gx - c, fy = gy - r;
  auto z = [&](int rr, int cc) {
    return terrain.HeightAt(t.hfield_x0 + cc * dx, t.hfield_y0 + rr * dy);
  };
  if (fx >= fy)
    return z(r, c) + fx * (z(r, c + 1) - z(r, c)) + fy * (z(r + 1, c + 1) - z(r, c + 1));
  return z(r, c) + fy * (z(r + 1, c) - z(r, c)) + fx * (z(r + 1, c + 1) - z(r + 1, c));
}

TEST(TerrainMjcf, RoughBecomesAHeightFieldWithTheSameHeights) {
  auto terrain = MakeRoughTerrain(1, 0.05);
  World world(RobotModel::Paper(), *terrain);
  const TerrainMjcf& t = world.terrain_mjcf();
  ASSERT_EQ(t.kind, "hfield");
  EXPECT_LT(t.hfield_border_step_m, 1e-3);
  std::mt19937_64 rng(3);
  const Eigen::Vector4d e = terrain->extent();
  std::uniform_real_distribution<double> ux(e[0], e[1]), uy(e[2], e[3]);
  double worst_vs_interpolant = 0.0, worst_vs_analytic = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double x = ux(rng), y = uy(rng);
    const double z_ray = RayHeight(world, x, y);
    worst_vs_interpolant =
        std::max(worst_vs_interpolant, std::abs(z_ray - HfieldInterpolant(*terrain, t, x, y)));
    worst_vs_analytic = std::max(worst_vs_analytic, std::abs(z_ray - terrain->HeightAt(x, y)));
  }
  std::printf("rough: worst |ray - interpolant| %.3g m, |ray - HeightAt| %.3g m, border %.3g m\n",
              worst_vs_interpolant, worst_vs_analytic, t.hfield_border_step_m);
  // MuJoCo stores the normalised samples as float: 2^-24 of the 0.1 m span.
  EXPECT_LT(worst_vs_interpolant, 1e-6);
  // Linear interpolation on a 1 cm grid of bumps with sigma >= 0.12 m (docs/SIMULATION.md).
  EXPECT_LT(worst_vs_analytic, 2e-4);
}

TEST(TerrainMjcf, RaysIgnoreTheRobot) {
  auto terrain = MakeFlatTerrain();
  World world(RobotModel::Paper(), *terrain);
  world.SetBasePose(LevelBasePose(BodyPose2{{1.0, 1.0}, 0.0}, 0.62));
  // Straight down through the trunk: the floor, not the trunk's top.
  const auto hit = world.CastTerrainRay({1.0, 1.0, 3.0}, {0.0, 0.0, -1.0});
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->p_W.z(), 0.0, 1e-12);
  EXPECT_EQ(world.GeomName(hit->geom), "terrain_floor");
}

}  // namespace
}  // namespace foothold
