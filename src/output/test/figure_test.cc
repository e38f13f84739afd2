// Figures drawn with Cairo: the canvas, the PNG and SVG outputs, determinism.
#include <gtest/gtest.h>

#include "foothold/output/canvas.h"

namespace foothold {
namespace {

TEST(CanvasTest, Placeholder) {
  Canvas canvas(10, 10);
  EXPECT_EQ(canvas.Finish().Rasterize().pixel(0, 0), colors::kWhite);
}

}  // namespace
}  // namespace foothold
