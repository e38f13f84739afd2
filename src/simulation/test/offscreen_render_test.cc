// RenderOffscreen: MuJoCo's own renderer through a surfaceless EGL context. Where this machine
// has no EGL the test is skipped with the reason the rendering gives.
#include "foothold/simulation/offscreen_render.h"

#include <gtest/gtest.h>

#include <set>

#include "foothold/base/error.h"
#include "foothold/terrain/terrain.h"

namespace foothold {
namespace {

// Distinct colours in the rectangle [x0, x1) x [y0, y1) of `r`.
std::size_t DistinctColours(const OffscreenRendering& r, int x0, int x1, int y0, int y1) {
  std::set<int> colours;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const std::size_t k = 3 * (static_cast<std::size_t>(y) * r.width + x);
      colours.insert((r.rgb[k] << 16) | (r.rgb[k + 1] << 8) | r.rgb[k + 2]);
    }
  }
  return colours.size();
}

TEST(OffscreenRender, DrawsTheRobotWhereTheCameraLooks) {
  auto terrain = MakeFlatTerrain();
  World world(RobotModel::Paper(), *terrain);
  OffscreenView view;
  view.lookat_W = {0.0, 0.0, 0.4};  // the trunk stands at the origin, 0.62 m up
  view.width_px = 320;
  view.height_px = 240;
  const OffscreenRendering r = RenderOffscreen(world, view);
  if (!r.ok()) GTEST_SKIP() << "no offscreen OpenGL here: " << r.error;
  ASSERT_EQ(r.width, 320);
  ASSERT_EQ(r.height, 240);
  ASSERT_EQ(r.rgb.size(), 320u * 240u * 3u);
  // The robot in the middle is shaded in many colours; far from it, above the floor's horizon,
  // the sky is few.
  EXPECT_GT(DistinctColours(r, 120, 200, 80, 160), 100u);
  view.lookat_W = {0.0, 30.0, 0.4};  // 30 m away: only the floor
  const OffscreenRendering away = RenderOffscreen(world, view);
  ASSERT_TRUE(away.ok()) << away.error;
  EXPECT_NE(away.rgb, r.rgb);
  EXPECT_LT(DistinctColours(away, 120, 200, 80, 160), DistinctColours(r, 120, 200, 80, 160));
}

TEST(OffscreenRender, RefusesAnImageSizeOutOfRange) {
  auto terrain = MakeFlatTerrain();
  World world(RobotModel::Paper(), *terrain);
  OffscreenView view;
  view.width_px = 8;
  EXPECT_THROW(RenderOffscreen(world, view), InputError);
  view.width_px = 640;
  view.height_px = 4096;
  EXPECT_THROW(RenderOffscreen(world, view), InputError);
}

}  // namespace
}  // namespace foothold
