#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <string>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/output/bar_chart.h"
#include "foothold/output/color_map.h"
#include "foothold/output/elevation_figure.h"
#include "foothold/output/html_report.h"
#include "foothold/output/image.h"
#include "foothold/output/line_plot.h"
#include "foothold/output/plot_axes.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

using ::foothold::testing::ScratchPath;

constexpr Rgb kPaint{200, 40, 10};

// Pixels of `color` (each channel within `tolerance`: anti-aliased strokes reach 254/255 of
// their colour), in or outside `inside` when given.
int CountColor(const Image& image, Rgb color, const PixelRect* inside = nullptr,
               bool outside = false, int tolerance = 0) {
  int n = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const Rgb p = image.pixel(x, y);
      if (std::abs(p.r - color.r) > tolerance || std::abs(p.g - color.g) > tolerance ||
          std::abs(p.b - color.b) > tolerance)
        continue;
      if (inside) {
        const bool in = inside->Contains(x, y);
        if (in == outside) continue;
      }
      ++n;
    }
  }
  return n;
}

TEST(ColorMapTest, ViridisEndpoints) {
  const Rgb lo = ColorMap(0.0, ColorMapKind::kViridis);
  const Rgb hi = ColorMap(1.0, ColorMapKind::kViridis);
  EXPECT_NEAR(lo.r, 68, 1);
  EXPECT_NEAR(lo.g, 1, 1);
  EXPECT_NEAR(lo.b, 84, 1);
  EXPECT_NEAR(hi.r, 253, 1);
  EXPECT_NEAR(hi.g, 231, 1);
  EXPECT_NEAR(hi.b, 37, 1);
  // matplotlib's viridis(0.5) is (33, 145, 140).
  const Rgb mid = ColorMap(0.5);
  EXPECT_NEAR(mid.r, 33, 2);
  EXPECT_NEAR(mid.g, 145, 2);
  EXPECT_NEAR(mid.b, 140, 2);
}

TEST(ColorMapTest, ClampsNanAndRange) {
  EXPECT_EQ(ColorMap(-3.0), ColorMap(0.0));
  EXPECT_EQ(ColorMap(7.0, ColorMapKind::kTurbo), ColorMap(1.0, ColorMapKind::kTurbo));
  EXPECT_EQ(ColorMap(std::nan("")), kInvalidColor);
  EXPECT_EQ(ColorMapRange(std::nan(""), 0.0, 1.0), kInvalidColor);
  EXPECT_EQ(ColorMapRange(2.5, 2.0, 3.0), ColorMap(0.5));
  // Neither map ever produces the invalid gray.
  for (int k = 0; k <= 1000; ++k) {
    EXPECT_NE(ColorMap(k / 1000.0, ColorMapKind::kViridis), kInvalidColor);
    EXPECT_NE(ColorMap(k / 1000.0, ColorMapKind::kTurbo), kInvalidColor);
  }
  // Turbo-like: cool at 0, hot at 1.
  const Rgb cold = ColorMap(0.1, ColorMapKind::kTurbo), hot = ColorMap(0.9, ColorMapKind::kTurbo);
  EXPECT_GT(cold.b, cold.r);
  EXPECT_GT(hot.r, hot.b);
}

TEST(ColorMapTest, ColorBarGradientRunsBottomToTop) {
  Canvas canvas(200, 300, colors::kWhite);
  const PixelRect bar{20, 40, 20, 200};
  DrawColorBar(canvas, bar,
               {0.0, 1.0, ColorMapKind::kViridis, "elevation [m]", 15.0, colors::kBlack});
  const Figure figure = canvas.Finish();
  const Image image = figure.Rasterize();
  EXPECT_TRUE(figure.HasText("elevation [m]"));
  EXPECT_TRUE(figure.HasText("0.0") && figure.HasText("1.0"));
  EXPECT_EQ(image.pixel(30, bar.bottom()), ColorMap(0.5 / 200.0));
  EXPECT_EQ(image.pixel(30, bar.y), ColorMap(1.0 - 0.5 / 200.0));
  // Title above the bar, tick labels to its right.
  const PixelRect above{0, 0, 200, bar.y - 2};
  EXPECT_GT(CountColor(image, colors::kBlack, &above), 0);
  const PixelRect right{bar.x + bar.width + 8, bar.y - 10, 100, bar.height + 20};
  EXPECT_GT(CountColor(image, colors::kBlack, &right), 0);
}

TEST(PlotAxesTest, TransformMapsCornersAndInverts) {
  const PlotTransform t({100, 50, 400, 200}, {0.0, 2.0}, {-1.0, 0.0});
  EXPECT_DOUBLE_EQ(t.ToPixel(0.0, 0.0).x, 99.5);
  EXPECT_DOUBLE_EQ(t.ToPixel(0.0, 0.0).y, 49.5);
  EXPECT_DOUBLE_EQ(t.ToPixel(2.0, -1.0).x, 499.5);
  EXPECT_DOUBLE_EQ(t.ToPixel(2.0, -1.0).y, 249.5);
  EXPECT_DOUBLE_EQ(t.x_scale(), 200.0);
  EXPECT_NEAR(t.XAt(t.ToPixel(1.234, -0.5).x), 1.234, 1e-12);
  EXPECT_NEAR(t.YAt(t.ToPixel(1.234, -0.37).y), -0.37, 1e-12);
}

TEST(PlotAxesTest, NiceTicksAndFormatting) {
  const std::vector<double> t = NiceTicks(0.0, 1.0, 6);
  ASSERT_EQ(t.size(), 6u);
  for (std::size_t k = 0; k < t.size(); ++k) EXPECT_NEAR(t[k], 0.2 * k, 1e-12);
  const std::vector<double> u = NiceTicks(-0.13, 0.42, 8);
  ASSERT_FALSE(u.empty());
  EXPECT_NEAR(u.front(), -0.1, 1e-12);
  EXPECT_NEAR(u.back(), 0.4, 1e-12);
  EXPECT_NEAR(u[1] - u[0], 0.1, 1e-12);
  EXPECT_LE(NiceTicks(0.0, 1000.0, 3).size(), 3u);
  EXPECT_EQ(FormatTick(0.15, 0.05), "0.15");
  EXPECT_EQ(FormatTick(2.0, 0.5), "2.0");
  EXPECT_EQ(FormatTick(200.0, 50.0), "200");
  EXPECT_EQ(FormatTick(-1e-17, 0.1), "0.0");
  // A 64-character buffer cut these off: every digit is kept.
  const std::string e63 = FormatTick(1e63, 1e62);
  EXPECT_EQ(e63.size(), 64u) << e63;
  EXPECT_EQ(e63.substr(0, 17), "10000000000000000");
  EXPECT_EQ(FormatTick(1e300, 1e299).size(), 301u);
  EXPECT_EQ(FormatTick(-1e308, 1e307).size(), 310u);
  EXPECT_EQ(FormatTick(-1e308, 1e307).front(), '-');
  EXPECT_EQ(FormatTick(1e63, 0.001).size(), 64u + 4u);
  EXPECT_EQ(FormatTick(std::nan(""), 1.0), "nan");
}

/// A 4 x 3 map with 0.1 m cells at origin (1, 2): z = 0.01 (i + 4 j), cell (3, 2) raised to
/// 0.5 m, cell (0, 0) left empty (invalid).
ElevationMap TinyMap() {
  GridGeometry g;
  g.origin = {1.0, 2.0};
  g.resolution_m = 0.1;
  g.cols = 4;
  g.rows = 3;
  ElevationMap map(g, 0.0);
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 4; ++i) {
      if (i == 0 && j == 0) continue;
      const double z = (i == 3 && j == 2) ? 0.5 : 0.01 * (i + 4 * j);
      const Eigen::Vector2d c = g.CellCenter({i, j});
      EXPECT_TRUE(map.AddPoint({c.x() + 0.01, c.y() - 0.02, z}));
      EXPECT_TRUE(map.AddPoint({c.x() - 0.02, c.y() + 0.01, z}));
    }
  }
  return map;
}

Rgb PixelAtWorld(const Image& image, const PlotTransform& t, const Eigen::Vector2d& p) {
  const PixelPoint px = t.ToPixel(p.x(), p.y());
  return image.pixel(static_cast<int>(std::lround(px.x)), static_cast<int>(std::lround(px.y)));
}

TEST(ElevationFigureTest, CellsAtTheirPlaceInTheirColour) {
  const ElevationMap map = TinyMap();
  MapFigureOptions options;
  options.title = "tiny map";
  options.plot_size_px = 400;
  const Image image = RenderElevationMapFigure(map, options).Rasterize();
  const PlotTransform t = ElevationFigureTransform(map, options);
  EXPECT_EQ(t.area().width, 400);
  EXPECT_EQ(t.area().height, 300);  // Equal scale on x and y.
  const GridGeometry& g = map.geometry();
  // Highest cell at the top of the colour map, the lowest valid one (1, 0) at the bottom.
  EXPECT_EQ(PixelAtWorld(image, t, g.CellCenter({3, 2})), ColorMap(1.0));
  EXPECT_EQ(PixelAtWorld(image, t, g.CellCenter({1, 0})), ColorMap(0.0));
  EXPECT_EQ(PixelAtWorld(image, t, g.CellCenter({0, 0})), kInvalidColor);
  // Cell (2, 1): z = 0.06 of the range 0.01 .. 0.5.
  EXPECT_EQ(PixelAtWorld(image, t, g.CellCenter({2, 1})), ColorMap((0.06 - 0.01) / 0.49));
  // The whole of the highest cell's square (inset by a pixel) has its colour: y points up.
  const PixelPoint a = t.ToPixel(1.3, 2.3), b = t.ToPixel(1.4, 2.2);
  for (int y = static_cast<int>(a.y) + 2; y < static_cast<int>(b.y) - 1; ++y) {
    for (int x = static_cast<int>(a.x) + 2; x < static_cast<int>(b.x) - 1; ++x) {
      ASSERT_EQ(image.pixel(x, y), ColorMap(1.0)) << x << "," << y;
    }
  }
  // The colour bar (right of the map) shows both ends of viridis; there is a frame and text.
  EXPECT_GT(CountColor(image, ColorMap(1.0 - 0.5 / 300.0)), 0);
  EXPECT_GT(image.width(), t.area().right() + 100);
}

TEST(ElevationFigureTest, OverlaysAndCostLayer) {
  const ElevationMap map = TinyMap();
  const GridGeometry& g = map.geometry();
  MapFigureOptions options;
  options.plot_size_px = 400;
  options.body_center_W = Eigen::Vector2d(1.2, 2.15);
  options.heading_rad = 0.0;
  options.heading_arrow_length_m = 0.1;
  options.default_footholds_W = {g.CellCenter({1, 1})};
  options.default_foothold_labels = {"LF"};
  options.chosen_footholds_W = {g.CellCenter({2, 2})};
  options.candidate_regions_W = {{Eigen::Vector2d(1.02, 2.02), Eigen::Vector2d(1.18, 2.02),
                                  Eigen::Vector2d(1.18, 2.28), Eigen::Vector2d(1.02, 2.28)}};
  CellScalarOverlay cost;
  cost.values.assign(g.cell_count(), std::numeric_limits<double>::quiet_NaN());
  cost.values[g.Linear({3, 0})] = 0.0;
  cost.values[g.Linear({3, 1})] = 1.0;
  options.cell_overlay = cost;
  const Image image = RenderElevationMapFigure(map, options).Rasterize();
  const PlotTransform t = ElevationFigureTransform(map, options);
  EXPECT_EQ(PixelAtWorld(image, t, g.CellCenter({3, 0})), ColorMap(0.0, ColorMapKind::kTurbo));
  EXPECT_EQ(PixelAtWorld(image, t, g.CellCenter({3, 1})), ColorMap(1.0, ColorMapKind::kTurbo));
  EXPECT_EQ(PixelAtWorld(image, t, g.CellCenter({3, 2})), ColorMap(1.0));  // NaN: elevation
  EXPECT_EQ(PixelAtWorld(image, t, g.CellCenter({1, 1})), colors::kRed);
  // The chosen foothold's hollow diamond: magenta 9.5 px above its centre, the elevation inside.
  const PixelPoint chosen = t.ToPixel(g.CellCenter({2, 2}).x(), g.CellCenter({2, 2}).y());
  EXPECT_EQ(image.pixel(static_cast<int>(std::lround(chosen.x)),
                        static_cast<int>(std::lround(chosen.y - 9.5))),
            colors::kMagenta);
  EXPECT_EQ(PixelAtWorld(image, t, g.CellCenter({2, 2})), ColorMap((0.01 * (2 + 8) - 0.01) / 0.49));
  // The candidate region's edge is red; the body centre ring green, 9 px from the centre.
  EXPECT_EQ(PixelAtWorld(image, t, {1.1, 2.02}), colors::kRed);
  const PixelPoint c = t.ToPixel(1.2, 2.15);
  EXPECT_EQ(image.pixel(static_cast<int>(std::lround(c.x)), static_cast<int>(std::lround(c.y - 9))),
            colors::kGreen);
  // Two colour bars: the figure is wider than without the cost layer.
  MapFigureOptions plain;
  plain.plot_size_px = 400;
  EXPECT_GT(image.width(), RenderElevationMapFigure(map, plain).width() + 60);
}

TEST(ElevationFigureTest, RejectsBadOverlay) {
  const ElevationMap map = TinyMap();
  MapFigureOptions options;
  options.cell_overlay = CellScalarOverlay{};
  options.cell_overlay->values.assign(5, 0.0);
  EXPECT_THROW(RenderElevationMapFigure(map, options), InputError);
  MapFigureOptions labels;
  labels.default_footholds_W = {{1.1, 2.1}};
  labels.default_foothold_labels = {"LF", "RF"};
  EXPECT_THROW(RenderElevationMapFigure(map, labels), InputError);
  EXPECT_THROW(RenderElevationMapFigure(ElevationMap(), MapFigureOptions{}), InputError);
}

TEST(ElevationFigureTest, LabelsNearTheMapCornersStayInsideTheMapArea) {
  const ElevationMap map = TinyMap();
  const GridGeometry& g = map.geometry();
  const double x0 = g.origin.x(), y0 = g.origin.y();
  const double x1 = x0 + g.cols * g.resolution_m, y1 = y0 + g.rows * g.resolution_m;
  MapFigureOptions options;
  options.plot_size_px = 200;
  // A robot in a corner: footholds at (and just inside) every corner and edge of the map.
  options.default_footholds_W = {{x0, y0}, {x1, y1},        {x0, y1},
                                 {x1, y0}, {x0 + 0.01, y1}, {0.5 * (x0 + x1), y1}};
  options.default_foothold_labels = {"LF", "RF", "LB", "RB", "longer label", "edge"};
  options.points = {{{x0 + 0.001, y0 + 0.001}, colors::kBlue, MarkerShape::kDot, 6.0, "corner"}};
  const PlotTransform t = ElevationFigureTransform(map, options);
  const std::vector<PixelRect> boxes = ElevationFigureLabelBoxes(map, options);
  ASSERT_EQ(boxes.size(), 7u);
  const Image image = RenderElevationMapFigure(map, options).Rasterize();
  for (const PixelRect& b : boxes) {
    EXPECT_FALSE(b.empty());
    EXPECT_GE(b.x, t.area().x);
    EXPECT_GE(b.y, t.area().y);
    EXPECT_LE(b.right(), t.area().right());
    EXPECT_LE(b.bottom(), t.area().bottom());
    EXPECT_TRUE(image.Contains(b.x, b.y) && image.Contains(b.right(), b.bottom()));
  }
  // Away from the edges a label keeps its place up and to the left of the marker.
  const PixelRect bounds{0, 0, 400, 400};
  const LabelPlacement p = PlaceMarkerLabel({200, 200}, 8.0, "LF", bounds);
  EXPECT_LE(p.box.right(), 192 + 1);  // right-aligned at x - 8, plus the 1 px halo
  EXPECT_GE(p.box.right(), 192 - 3);
  EXPECT_LT(p.box.bottom(), 200);
  // At the top-left corner it flips below and to the right.
  const LabelPlacement q = PlaceMarkerLabel({2, 2}, 8.0, "LF", bounds);
  EXPECT_GT(q.box.x, 2);
  EXPECT_GT(q.box.y, 2);
  // Text wider than the bounds keeps its left edge inside.
  const LabelPlacement w = PlaceMarkerLabel({10, 10}, 8.0, "a very long label", {0, 0, 30, 30});
  EXPECT_EQ(w.box.x, 0);
}

TEST(ElevationFigureTest, CategoriesHatchingWindowAndColours) {
  const ElevationMap map = TinyMap();
  const GridGeometry& g = map.geometry();
  MapFigureOptions options;
  options.plot_size_px = 400;
  CellCategoryOverlay classes;
  classes.category.assign(g.cell_count(), -1);
  classes.categories = {{"plain", Rgb{55, 55, 55}, std::nullopt},
                        {"hatched", Rgb{55, 55, 55}, Rgb{175, 175, 175}}};
  classes.category[g.Linear({1, 1})] = 0;
  classes.category[g.Linear({2, 1})] = 1;
  options.cell_categories = classes;
  CellColorOverlay rgb;
  rgb.colors.assign(g.cell_count(), std::nullopt);
  rgb.colors[g.Linear({3, 1})] = Rgb{1, 2, 3};
  options.cell_colors = rgb;
  const Image image = RenderElevationMapFigure(map, options).Rasterize();
  const PlotTransform t = ElevationFigureTransform(map, options);
  EXPECT_EQ(PixelAtWorld(image, t, g.CellCenter({1, 1})), (Rgb{55, 55, 55}));
  EXPECT_EQ(PixelAtWorld(image, t, g.CellCenter({3, 1})), (Rgb{1, 2, 3}));
  // The hatched cell has both the fill and the stripes; the plain one no stripes.
  const PixelPoint a = t.ToPixel(g.CellCenter({2, 1}).x(), g.CellCenter({2, 1}).y());
  const PixelRect hatched_cell{static_cast<int>(a.x) - 30, static_cast<int>(a.y) - 30, 60, 60};
  EXPECT_GT(CountColor(image, Rgb{175, 175, 175}, &hatched_cell, false, 2), 200);
  EXPECT_GT(CountColor(image, Rgb{55, 55, 55}, &hatched_cell), 400);
  // Without elevation the valid cells outside the overlays are the invalid colour.
  options.draw_elevation = false;
  const Image bare = RenderElevationMapFigure(map, options).Rasterize();
  EXPECT_EQ(PixelAtWorld(bare, t, g.CellCenter({3, 2})), kInvalidColor);
  EXPECT_LT(bare.width(), image.width());  // no elevation colour bar
  // A window of the four cells (1..2, 1..2) rounded outwards; the elevation range is theirs.
  MapFigureOptions zoom;
  zoom.plot_size_px = 200;
  const Eigen::Vector2d c11 = g.CellCenter({1, 1}), c22 = g.CellCenter({2, 2});
  zoom.window = MapWindow{{c11.x() - 0.04, c22.x() + 0.04}, {c11.y() - 0.04, c22.y() + 0.04}};
  const PlotTransform tz = ElevationFigureTransform(map, zoom);
  EXPECT_NEAR(tz.x_range().min, c11.x() - 0.05, 1e-12);
  EXPECT_NEAR(tz.x_range().max, c22.x() + 0.05, 1e-12);
  const Image zoomed = RenderElevationMapFigure(map, zoom).Rasterize();
  EXPECT_EQ(PixelAtWorld(zoomed, tz, c22), ColorMap(1.0));  // highest of the four
  EXPECT_EQ(PixelAtWorld(zoomed, tz, c11), ColorMap(0.0));  // lowest of the four
  zoom.window = MapWindow{{10.0, 11.0}, {10.0, 11.0}};
  EXPECT_THROW(RenderElevationMapFigure(map, zoom), InputError);
  options.cell_categories->category[0] = 2;
  EXPECT_THROW(RenderElevationMapFigure(map, options), InputError);
}

TEST(PngTest, RoundTripThroughStbImage) {
  Image image(37, 23, {10, 20, 30});
  for (int x = 3; x < 13; ++x) image.SetPixel(x, 4, kPaint);
  image.SetPixel(36, 22, {0, 255, 0});
  const std::string path = ScratchPath("round_trip.png");
  image.SavePng(path);
  const Image decoded = Image::LoadPng(path);
  EXPECT_EQ(decoded.width(), 37);
  EXPECT_EQ(decoded.height(), 23);
  EXPECT_EQ(decoded.data(), image.data());
  EXPECT_EQ(ReadWholeFile(path, "png").substr(1, 3), "PNG");
}

TEST(PngTest, LoadRejectsWhatIsNotAPng) {
  const std::string path = ScratchPath("not_a.png");
  WriteFileAtomically(path, [](std::ostream& out) { out << "plain text"; });
  try {
    Image::LoadPng(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("PNG image '" + path + "' is not a PNG"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(Image::LoadPng(ScratchPath("missing.png")), InputError);
}

// A header that claims 10,000 x 10,000 px (300 MB of RGB) inside a few bytes is refused before
// any pixel is allocated: the sides are within 32,768 px, the pixel count is not.
TEST(PngTest, AHeaderClaimingMorePixelsThanTheLimitIsRefusedBeforeDecoding) {
  const std::string png = Image(2, 2).EncodePng();
  std::string huge = png;
  // IHDR's width and height are the big-endian words at bytes 16 and 20.
  for (const int at : {16, 20}) {
    const std::uint32_t side = 10000;
    huge[at] = static_cast<char>(side >> 24);
    huge[at + 1] = static_cast<char>((side >> 16) & 0xff);
    huge[at + 2] = static_cast<char>((side >> 8) & 0xff);
    huge[at + 3] = static_cast<char>(side & 0xff);
  }
  try {
    Image::DecodePng(huge, "claimed.png");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("10000 x 10000 px, more than 67108864 pixels"),
              std::string::npos)
        << e.what();
  }
}

// A chunk that claims more bytes than the file holds is refused before stb_image allocates what
// it claims (an IDAT length of 2 GB in a 70-byte file took seconds and gigabytes before).
TEST(PngTest, AChunkLongerThanTheFileIsRefusedBeforeDecoding) {
  std::string png = Image(2, 2).EncodePng();
  const std::size_t idat = png.find("IDAT");
  ASSERT_NE(idat, std::string::npos);
  png[idat - 4] = static_cast<char>(0x7f);  // the IDAT length's high byte: ~2.1e9 bytes
  try {
    Image::DecodePng(png, "lying.png");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("more than the"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bytes left"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(Image::DecodePng(Image(2, 2).EncodePng(), "good.png"));
}

TEST(PngTest, UnwritablePathThrowsAndLeavesNothing) {
  const Image image(4, 4);
  const std::string path = ScratchPath("no_such_dir/x.png");
  EXPECT_THROW(image.SavePng(path), InputError);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(LinePlotTest, ATitleWiderThanThePlotStaysInsideTheImage) {
  // A legend takes the right part of the figure, so the plot area is narrower than this title;
  // centred over the plot it would start left of column 0.
  const std::string title = "accuracy against expert noise (1,000 groups per leg)";
  LinePlot plot(title, "x", "y");
  LineSeries s;
  s.name = "a series with a long legend entry";
  s.color = kPaint;
  s.x = {0.0, 1.0};
  s.y = {0.0, 1.0};
  plot.AddSeries(s);
  const Image image = plot.Render(960, 300).Rasterize();
  ASSERT_LT(TextWidth(title, FigureStyle{}.title_size), image.width());
  int min_x = image.width(), max_x = -1;
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < image.width(); ++x) {
      if (image.pixel(x, y) != FigureStyle{}.background) {
        min_x = std::min(min_x, x);
        max_x = std::max(max_x, x);
      }
    }
  }
  ASSERT_GE(max_x, 0) << "no title drawn";
  EXPECT_GE(min_x, 2);  // not cut at the left edge
  EXPECT_LE(max_x, image.width() - 3);
  // The whole title is there (its ink is a little narrower than its advance width).
  EXPECT_GE(max_x - min_x + 1, TextWidth(title, FigureStyle{}.title_size) - 8);
}

TEST(LinePlotTest, ConstantSeriesIsOneRowAcrossThePlot) {
  LinePlot plot("pitch", "time [s]", "angle [deg]");
  LineSeries s;
  s.name = "pitch";
  s.color = kPaint;
  for (int k = 0; k <= 100; ++k) {
    s.x.push_back(k * 0.1);
    s.y.push_back(1.0);
  }
  plot.AddSeries(s);
  plot.AddHorizontalBand({-2.0, 2.0, "+-2 deg", {200, 225, 245}});
  plot.AddVerticalMarker({5.0, "t1", colors::kGreen});
  plot.SetYRange({-3.0, 3.0});
  const Image image = plot.Render(800, 500).Rasterize();
  std::set<int> rows, cols;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      if (image.pixel(x, y) == kPaint) {
        rows.insert(y);
        cols.insert(x);
      }
    }
  }
  ASSERT_FALSE(rows.empty());
  // The long constant line: the rows holding many series pixels are one 2 px stroke (the
  // legend's short sample holds fewer than 100 per row).
  std::set<int> line_rows;
  for (int y : rows) {
    int n = 0;
    for (int x = 0; x < image.width(); ++x) n += image.pixel(x, y) == kPaint;
    if (n >= 100) line_rows.insert(y);
  }
  ASSERT_FALSE(line_rows.empty());
  EXPECT_LE(*line_rows.rbegin() - *line_rows.begin(), 1);
  EXPECT_GE(*cols.rbegin() - *cols.begin(), 500);
  EXPECT_GT(CountColor(image, {200, 225, 245}), 10000);  // The band.
  EXPECT_GT(CountColor(image, colors::kGreen), 50);      // The dashed marker and its label.
  LineSeries bad;
  bad.x = {1, 2};
  bad.y = {1};
  EXPECT_THROW(plot.AddSeries(bad), InputError);
  EXPECT_THROW(LinePlot("empty", "x", "y").Render(), InputError);
}

TEST(BarChartTest, StackHeightsAreProportional) {
  constexpr Rgb kEdge{230, 120, 40}, kCollision{60, 110, 190};
  BarChart chart("failure rate", "failure rate [%]", {"edge", "collision"}, {kEdge, kCollision});
  chart.AddGroup({"static gait", {{"", {30.0, 20.0}, AxisRange{40.0, 60.0}}}, 69.0});
  chart.AddGroup({"rect", {{"", {3.0, 2.0}, std::nullopt}}, 5.0});
  chart.SetYRange({0.0, 100.0});
  const Image image = chart.Render(800, 500).Rasterize();
  // Count the rows of each colour in the first bar's column (the tallest).
  int edge_rows = 0, collision_rows = 0;
  int best_x = -1, best_count = 0;
  for (int x = 0; x < image.width(); ++x) {
    int n = 0;
    for (int y = 0; y < image.height(); ++y) n += image.pixel(x, y) == kEdge;
    if (n > best_count) {
      best_count = n;
      best_x = x;
    }
  }
  ASSERT_GE(best_x, 0);
  for (int y = 0; y < image.height(); ++y) {
    edge_rows += image.pixel(best_x, y) == kEdge;
    collision_rows += image.pixel(best_x, y) == kCollision;
  }
  EXPECT_NEAR(static_cast<double>(edge_rows) / collision_rows, 1.5, 0.1);
  EXPECT_THROW(chart.AddGroup({"bad", {{"", {1.0}, std::nullopt}}, std::nullopt}), InputError);
  EXPECT_THROW(chart.AddGroup({"neg", {{"", {-1.0, 1.0}, std::nullopt}}, std::nullopt}),
               InputError);
  EXPECT_THROW(BarChart("t", "y", {"a"}, {}), InputError);
}

TEST(HtmlReportTest, EscapesText) {
  EXPECT_EQ(HtmlEscape("<a&b>"), "&lt;a&amp;b&gt;");
  EXPECT_EQ(HtmlEscape("\"x\" 'y'"), "&quot;x&quot; &#39;y&#39;");
  HtmlReport report("Report <1> & more");
  report.AddSection("Costs & <weights>");
  report.AddParagraph("x < y & z > w");
  report.AddPreformatted("a  <b>\n  c");
  report.AddTable({"leg", "<acc>"}, {{"LF", "0.9 & 1"}, {"RB", "<0.8>"}});
  report.AddImage("map.png", "the map <top view>");
  const std::string html = report.ToHtml();
  EXPECT_NE(html.find("<title>Report &lt;1&gt; &amp; more</title>"), std::string::npos);
  EXPECT_NE(html.find("<h2>Costs &amp; &lt;weights&gt;</h2>"), std::string::npos);
  EXPECT_NE(html.find("<p>x &lt; y &amp; z &gt; w</p>"), std::string::npos);
  EXPECT_NE(html.find("<pre>a  &lt;b&gt;\n  c</pre>"), std::string::npos);
  EXPECT_NE(html.find("<td>0.9 &amp; 1</td>"), std::string::npos);
  EXPECT_NE(html.find("<img src=\"map.png\""), std::string::npos);
  EXPECT_EQ(html.find("<acc>"), std::string::npos);
  EXPECT_EQ(html.find("<weights>"), std::string::npos);
  EXPECT_NE(html.find("<style>"), std::string::npos);  // Self-contained: inline CSS.
  const std::string path = ScratchPath("index.html");
  report.Write(path);
  EXPECT_EQ(ReadWholeFile(path, "report"), html);
}

TEST(HtmlReportTest, RejectsBadInput) {
  HtmlReport report("r");
  EXPECT_THROW(report.AddTable({"a", "b"}, {{"1"}}), InputError);
  EXPECT_THROW(report.AddImage("/tmp/x.png", ""), InputError);
  EXPECT_THROW(report.AddImage("../x.png", ""), InputError);
  EXPECT_THROW(report.AddImage("http://example.org/x.png", ""), InputError);
  EXPECT_THROW(report.AddImage("", ""), InputError);
  EXPECT_NO_THROW(report.AddImage("figures/map.png", ""));
  EXPECT_EQ(report.block_count(), 1u);
}

TEST(HtmlReportTest, LinkedParagraphEscapesAndRefusesUrls) {
  HtmlReport report("r");
  report.AddLinkedParagraph("why <this>", "docs/A.md, \"B\"", "../docs/A.md");
  const std::string html = report.ToHtml();
  EXPECT_NE(
      html.find("<p>why &lt;this&gt; <a href=\"../docs/A.md\">docs/A.md, &quot;B&quot;</a></p>"),
      std::string::npos)
      << html;
  for (const char* bad : {"", "/abs/A.md", "https://example.org/A.md", "file:///A.md"}) {
    EXPECT_THROW(report.AddLinkedParagraph("t", "l", bad), InputError) << bad;
  }
  EXPECT_EQ(report.block_count(), 1u);
}

}  // namespace
}  // namespace foothold
