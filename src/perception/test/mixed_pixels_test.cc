// The mixed-pixel filter (docs/SIMULATION.md, "Mixed pixels in the map"): organized frames whose
// geometry is known exactly, a point floating across a depth edge, a thin object, planes seen
// below and beyond the grazing limit, and bad frames.
#include "foothold/perception/mixed_pixels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "foothold/base/error.h"
#include "foothold/base/geometry.h"

namespace foothold {
namespace {

// A frame of one image row: pixel u sees along the ray through (x = (u - 3) * 0.01, 0, 1) and
// returns the point at `range[u]` along it (no point where the range is 0).
OrganizedPoints Row(const std::vector<double>& range) {
  OrganizedPoints f;
  f.width = static_cast<int>(range.size());
  f.height = 1;
  for (int u = 0; u < f.width; ++u) {
    if (range[static_cast<std::size_t>(u)] == 0.0) continue;
    const Eigen::Vector3d ray = Eigen::Vector3d((u - 3) * 0.01, 0.0, 1.0).normalized();
    f.points_C.push_back(range[static_cast<std::size_t>(u)] * ray);
    f.pixel.push_back(u);
  }
  return f;
}

// A frame of one image column looking at the plane z = 1 tilted about the x axis so that the
// central ray meets it at `incidence_deg`: pixel v's ray (0, (v - 3) * 0.002, 1) cut with the
// plane through (0, 0, 1) of normal (0, -sin, cos)... in the plane x = 0 seen edge-on at
// incidence_deg.
OrganizedPoints TiltedPlaneColumn(double incidence_deg) {
  OrganizedPoints f;
  f.width = 1;
  f.height = 7;
  const double a = DegToRad(incidence_deg);
  const Eigen::Vector3d n(0.0, -std::sin(a), std::cos(a));
  for (int v = 0; v < 7; ++v) {
    const Eigen::Vector3d ray(0.0, (v - 3) * 0.002, 1.0);
    const double t = n.dot(Eigen::Vector3d(0, 0, 1)) / n.dot(ray);
    f.points_C.push_back(t * ray);
    f.pixel.push_back(v);
  }
  return f;
}

TEST(MixedPixels, APointBetweenAnEdgeAndTheBackgroundIsMixedAndTheEdgeIsNot) {
  // Pixels 0-2 on a near surface at 1 m, pixel 3 halfway along its ray, 4-6 on the far one.
  const OrganizedPoints f = Row({1.0, 1.0, 1.0, 1.5, 2.0, 2.0, 2.0});
  const std::vector<bool> mixed = FindMixedPixels(f, {});
  ASSERT_EQ(mixed.size(), 7u);
  for (int k = 0; k < 7; ++k) EXPECT_EQ(mixed[static_cast<std::size_t>(k)], k == 3) << k;
}

TEST(MixedPixels, AThinObjectAndASurfaceFacingTheCameraAreKept) {
  // One pixel nearer than both neighbours: a pole, not a point between two surfaces.
  const std::vector<bool> pole = FindMixedPixels(Row({2.0, 2.0, 2.0, 1.0, 2.0, 2.0, 2.0}), {});
  for (const bool m : pole) EXPECT_FALSE(m);
  const std::vector<bool> wall = FindMixedPixels(Row({1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0}), {});
  for (const bool m : wall) EXPECT_FALSE(m);
  // No neighbour on one side, up to two pixels away: nothing to float between.
  const std::vector<bool> gap = FindMixedPixels(Row({1.0, 0.0, 0.0, 1.5, 2.0, 2.0, 2.0}), {});
  for (const bool m : gap) EXPECT_FALSE(m);
  // The neighbour one pixel beyond stands in for a missing (or mixed) one.
  const std::vector<bool> beyond = FindMixedPixels(Row({1.0, 1.0, 0.0, 1.5, 2.0, 2.0, 2.0}), {});
  ASSERT_EQ(beyond.size(), 6u);  // pixels 0, 1, 3, 4, 5, 6
  for (std::size_t k = 0; k < 6; ++k) EXPECT_EQ(beyond[k], k == 2) << k;
}

TEST(MixedPixels, APlaneIsKeptBelowTheGrazingLimitAndNotBeyondIt) {
  // The rays of the column are 0.11 deg apart, so the segments between neighbours on the plane
  // meet the rays at 90 deg minus the incidence, to within 0.4 deg.
  for (const double incidence : {0.0, 45.0, 70.0, 79.0}) {
    const std::vector<bool> mixed = FindMixedPixels(TiltedPlaneColumn(incidence), {});
    for (const bool m : mixed) EXPECT_FALSE(m) << incidence;
  }
  // Beyond 80 deg no camera of that limit returns the plane: the inner points are taken for
  // points floating along their rays (the two end pixels lack a neighbour).
  const std::vector<bool> grazing = FindMixedPixels(TiltedPlaneColumn(85.0), {});
  for (int v = 0; v < 7; ++v) EXPECT_EQ(grazing[static_cast<std::size_t>(v)], v > 0 && v < 6) << v;
  MixedPixelOptions wider;
  wider.max_incidence_deg = 88.0;
  for (const bool m : FindMixedPixels(TiltedPlaneColumn(85.0), wider)) EXPECT_FALSE(m);
}

TEST(MixedPixels, RemoveKeepsTheOtherPointsInOrder) {
  OrganizedPoints f = Row({1.0, 1.0, 1.0, 1.5, 2.0, 2.0, 2.0});
  const OrganizedPoints before = f;
  EXPECT_EQ(RemoveMixedPixels(&f, {}), 1u);
  ASSERT_EQ(f.points_C.size(), 6u);
  ASSERT_EQ(f.pixel.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    const std::size_t from = k < 3 ? k : k + 1;
    EXPECT_EQ(f.pixel[k], before.pixel[from]);
    EXPECT_EQ(f.points_C[k], before.points_C[from]);
  }
}

TEST(MixedPixels, ABadFrameOrOptionIsOneError) {
  const auto message = [](const OrganizedPoints& f, const MixedPixelOptions& o) -> std::string {
    try {
      FindMixedPixels(f, o);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  OrganizedPoints f = Row({1.0, 1.0, 1.0});
  f.pixel.pop_back();
  EXPECT_EQ(message(f, {}), "mixed pixels: 3 points but 2 pixel indices");
  f = Row({1.0, 1.0, 1.0});
  f.pixel[1] = 3;
  EXPECT_EQ(message(f, {}),
            "mixed pixels: point 1 has the pixel index 3, outside the 3 pixels of the frame");
  f.pixel[1] = 0;
  EXPECT_EQ(message(f, {}), "mixed pixels: points 0 and 1 share the pixel 0");
  f = Row({1.0, 1.0, 1.0});
  f.height = 0;
  EXPECT_EQ(message(f, {}), "mixed pixels: a frame of 3 x 0 pixels");
  MixedPixelOptions bad;
  bad.max_incidence_deg = 90.0;
  EXPECT_EQ(message(Row({1.0}), bad),
            "mixed pixel option max_incidence_deg must be in (0, 90) deg, got 90.000000");
}

}  // namespace
}  // namespace foothold
