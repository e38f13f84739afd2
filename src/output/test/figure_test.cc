// Figures drawn with Cairo: the canvas and its text, the PNG and SVG outputs and their
// determinism, and the selection figure's title, markers and leg labels.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "foothold/base/error.h"
#include "foothold/base/geometry.h"
#include "foothold/output/canvas.h"
#include "foothold/output/elevation_figure.h"
#include "foothold/output/html_report.h"
#include "foothold/output/selection_output.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/planning/foothold_selector.h"
#include "foothold/robot/robot_model.h"

namespace foothold {
namespace {

constexpr Rgb kPaint{200, 40, 10};

bool IsWhite(Rgb c) {
  return c == colors::kWhite;
}

TEST(CanvasTest, FillRectCoversExactlyItsPixels) {
  Canvas canvas(40, 30);
  const PixelRect rect{5, 6, 10, 4};
  canvas.FillRect(rect, kPaint);
  const Image image = canvas.Finish().Rasterize();
  ASSERT_EQ(image.width(), 40);
  ASSERT_EQ(image.height(), 30);
  for (int y = 0; y < 30; ++y) {
    for (int x = 0; x < 40; ++x) {
      EXPECT_EQ(image.pixel(x, y), rect.Contains(x, y) ? kPaint : colors::kWhite) << x << "," << y;
    }
  }
  EXPECT_THROW(Canvas(0, 10), InputError);
  EXPECT_THROW(Canvas(10, 40000), InputError);
}

TEST(CanvasTest, LinesCoverTheirRowsAndDiagonalsAreAntiAliased) {
  Canvas canvas(60, 40);
  canvas.DrawLine({10, 10}, {40, 10}, kPaint, 3.0);  // rows 9 .. 11
  canvas.DrawLine({5, 20}, {55, 35}, colors::kBlack, 1.5);
  const Image image = canvas.Finish().Rasterize();
  for (int x = 12; x <= 38; ++x) {
    for (int y = 9; y <= 11; ++y) EXPECT_EQ(image.pixel(x, y), kPaint) << x << "," << y;
    EXPECT_TRUE(IsWhite(image.pixel(x, 7)));
    EXPECT_TRUE(IsWhite(image.pixel(x, 13)));
  }
  int grey = 0;  // pixels the diagonal covers in part
  for (int y = 15; y < 40; ++y) {
    for (int x = 0; x < 60; ++x) {
      const Rgb p = image.pixel(x, y);
      grey += p.r == p.g && p.g == p.b && p.r > 0 && p.r < 255;
    }
  }
  EXPECT_GT(grey, 40);
}

TEST(TextTest, MetricsScaleWithTheSizeAndInkStaysInItsBounds) {
  EXPECT_NEAR(CapHeight(100.0), 72.9, 0.5);  // DejaVu Sans: capitals 0.729 em
  EXPECT_NEAR(TextWidth("Hg x=1.5 [m]", 30.0), 2.0 * TextWidth("Hg x=1.5 [m]", 15.0), 1.5);
  EXPECT_EQ(TextHeight("a\nb", 15.0), static_cast<int>(std::ceil(CapHeight(15) + LineHeight(15))));
  for (const double size : {10.0, 15.0, 24.0}) {
    Canvas canvas(300, 120);
    const std::string text = "Hg x=1.5 [m]";
    const TextStyle style{size, TextAlign::kLeft, TextBaseline::kTop};
    canvas.DrawText(20, 30, text, kPaint, style);
    const Image image = canvas.Finish().Rasterize();
    const PixelRect b = TextBounds(20, 30, text, style);
    EXPECT_LE(std::abs(b.x - 20), 1);
    EXPECT_LE(std::abs(b.y - 30), 1);
    int inside = 0, outside = 0;
    for (int y = 0; y < 120; ++y) {
      for (int x = 0; x < 300; ++x) {
        if (IsWhite(image.pixel(x, y))) continue;
        const PixelRect grown{b.x - 1, b.y - 1, b.width + 2, b.height + 2};
        (grown.Contains(x, y) ? inside : outside) += 1;
      }
    }
    EXPECT_GT(inside, 20) << size;
    EXPECT_EQ(outside, 0) << size;
  }
}

TEST(TextTest, AnchorsVerticalTextAndBytesOutsideAscii) {
  const std::string text = "Label 42";
  const PixelRect right = TextBounds(200, 50, text, {15, TextAlign::kRight, TextBaseline::kBottom});
  EXPECT_NEAR(right.x + right.width, 200, 1);
  const PixelRect centre =
      TextBounds(200, 50, text, {15, TextAlign::kCenter, TextBaseline::kMiddle});
  EXPECT_NEAR(centre.x + centre.width / 2.0, 200, 1);
  const PixelRect flat = TextBounds(0, 0, text, {15});
  const PixelRect up = TextBounds(100, 100, text, {15, TextAlign::kLeft, TextBaseline::kTop, true});
  EXPECT_NEAR(up.width, flat.height, 1);
  EXPECT_NEAR(up.height, flat.width, 1);
  EXPECT_NEAR(up.y + up.height, 100, 1);  // starts at the anchor and goes up
  Canvas canvas(100, 40);
  canvas.DrawText(5, 5, "caf\xc3\xa9", colors::kBlack);
  const Figure figure = canvas.Finish();
  EXPECT_TRUE(figure.HasText("caf??"));
  EXPECT_TRUE(TextBounds(5, 5, "").empty());
}

// A small map figure with every kind of content: cells (a raster), text, lines, markers.
ElevationMap SmallMap() {
  ElevationMap map(GridGeometry{{0.0, 0.0}, 0.05, 20, 16}, 0.0);
  for (int j = 0; j < 16; ++j) {
    for (int i = 0; i < 20; ++i) {
      if ((i + j) % 7 == 0) continue;
      const Eigen::Vector2d c = map.geometry().CellCenter({i, j});
      EXPECT_TRUE(map.AddPoint({c.x(), c.y(), 0.01 * i}));
    }
  }
  return map;
}

MapFigureOptions SmallFigure() {
  MapFigureOptions o;
  o.title = "small map";
  o.plot_size_px = 300;
  o.body_center_W = Eigen::Vector2d(0.5, 0.4);
  o.heading_rad = 0.3;
  o.default_footholds_W = {{0.7, 0.6}};
  o.default_foothold_labels = {"LF"};
  return o;
}

TEST(FigureTest, TheSameInputGivesTheSameBytes) {
  const ElevationMap map = SmallMap();
  const Figure a = RenderElevationMapFigure(map, SmallFigure());
  const Figure b = RenderElevationMapFigure(map, SmallFigure());
  EXPECT_EQ(a.EncodePng(), b.EncodePng());
  // Cairo numbers the SVG's images by a counter of the process; the ids are renumbered.
  EXPECT_EQ(a.ToSvg("f"), b.ToSvg("f"));
  EXPECT_NE(a.ToSvg("f"), a.ToSvg("g"));
}

TEST(FigureTest, SvgIsSizedInPixelsWithItsTextAndItsOwnIds) {
  const Figure figure = RenderElevationMapFigure(SmallMap(), SmallFigure());
  const std::string svg = figure.ToSvg("map7");
  ASSERT_EQ(svg.rfind("<svg", 0), 0u) << svg.substr(0, 80);
  EXPECT_NE(svg.find("width=\"" + std::to_string(figure.width()) + "px\""), std::string::npos);
  EXPECT_NE(svg.find(">small map</text>"), std::string::npos);
  EXPECT_NE(svg.find(">LF</text>"), std::string::npos);
  EXPECT_NE(svg.find(">elevation [m]</text>"), std::string::npos);
  EXPECT_NE(svg.find(">x [m]</text>"), std::string::npos);
  EXPECT_NE(svg.find("image-rendering:pixelated"), std::string::npos);
  // Every id is the prefix's; every reference names a defined id.
  std::set<std::string> ids;
  for (std::size_t at = svg.find(" id=\""); at != std::string::npos;
       at = svg.find(" id=\"", at + 1)) {
    const std::string id = svg.substr(at + 5, svg.find('"', at + 5) - at - 5);
    EXPECT_EQ(id.rfind("map7-", 0), 0u) << id;
    ids.insert(id);
  }
  EXPECT_GT(ids.size(), 5u);
  for (std::size_t at = svg.find("href=\"#"); at != std::string::npos;
       at = svg.find("href=\"#", at + 1)) {
    const std::string id = svg.substr(at + 7, svg.find('"', at + 7) - at - 7);
    EXPECT_TRUE(ids.count(id)) << id;
  }
}

TEST(FigureTest, ThePageInlinesEachFigureWithItsPngLink) {
  const Figure figure = RenderElevationMapFigure(SmallMap(), SmallFigure());
  HtmlReport report("figures");
  report.AddFigure(figure, "a.png", "first <figure>");
  report.AddFigure(figure, "b.png", "second");
  const std::string html = report.ToHtml();
  EXPECT_NE(html.find("<svg role=\"img\" aria-label=\"first &lt;figure&gt;\""), std::string::npos);
  EXPECT_NE(html.find("id=\"fig1-1\""), std::string::npos);
  EXPECT_NE(html.find("id=\"fig2-1\""), std::string::npos);
  EXPECT_NE(html.find("(<a href=\"a.png\">PNG</a>)"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_THROW(report.AddFigure(figure, "../x.png", ""), InputError);
}

// The paper's robot on a flat 3 x 3 m map, at (1.5, 1.5) heading 30 degrees.
struct FlatSelection {
  ElevationMap map{GridGeometry{{0.0, 0.0}, 0.02, 150, 150}, 0.0};
  BodyPose2 pose{{1.5, 1.5}, 30.0 * kRadPerDeg};
  SelectionResult result;
  FlatSelection() {
    for (int j = 0; j < 150; ++j) {
      for (int i = 0; i < 150; ++i) {
        const Eigen::Vector2d c = map.geometry().CellCenter({i, j});
        map.AddPoint({c.x(), c.y(), 0.0});
        map.AddPoint({c.x() + 0.005, c.y() - 0.005, 0.0});
      }
    }
    result = SelectFootholds(RobotModel::Paper(), map, PaperWeights(), pose);
  }
};

TEST(SelectionFigureTest, TheTitleNamesTheRobotAndTheBodyPose) {
  const FlatSelection s;
  const Figure figure = RenderSelectionFigure(s.map, s.result, "foothold cost", "go1", true);
  EXPECT_TRUE(figure.HasText("foothold cost"));
  EXPECT_TRUE(figure.HasText("robot go1, body centre (1.50, 1.50) m, heading 30.0 deg"));
  const Figure fig10 = RenderDefaultFootholdFigure(
      s.map, s.pose, PerLeg<Eigen::Vector2d>{{1, 1}, {1, 2}, {2, 1}, {2, 2}}, "Fig. 10", "paper");
  EXPECT_TRUE(fig10.HasText("robot paper, body centre (1.50, 1.50) m, heading 30.0 deg"));
}

// Fig. 11b's markers: the default foothold's red dot and the chosen one's magenta diamond are
// both seen, whatever their distance.
TEST(SelectionFigureTest, DefaultAndChosenFootholdsAreBothVisibleAtAnyDistance) {
  const FlatSelection s;
  const auto magenta = [](const Image& image) {
    int n = 0;
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) n += image.pixel(x, y) == colors::kMagenta;
    }
    return n;
  };
  const Eigen::Vector2d p(1.5, 1.5);
  for (const double offset_m : {0.0, 0.004, 0.01, 0.02, 0.05}) {
    MapFigureOptions o;
    o.plot_size_px = 600;  // 4 px per cell of 2 cm
    o.chosen_footholds_W = {p + Eigen::Vector2d(offset_m, offset_m / 2.0)};
    const int alone = magenta(RenderElevationMapFigure(s.map, o).Rasterize());
    o.default_footholds_W = {p};
    const PlotTransform t = ElevationFigureTransform(s.map, o);
    const Image image = RenderElevationMapFigure(s.map, o).Rasterize();
    const PixelPoint c = t.ToPixel(p.x(), p.y());
    // The dot is whole (drawn last); the diamond's outline keeps most of its pixels.
    for (const PixelPoint d : {PixelPoint{0, 0}, PixelPoint{2, 0}, PixelPoint{0, -2}}) {
      EXPECT_EQ(image.pixel(static_cast<int>(std::lround(c.x + d.x)),
                            static_cast<int>(std::lround(c.y + d.y))),
                colors::kRed)
          << offset_m;
    }
    EXPECT_GT(alone, 50) << offset_m;
    EXPECT_GE(magenta(image), 0.8 * alone) << offset_m;
  }
}

// The leg labels of Fig. 11b: outside every rectangle, away from its corners, apart.
TEST(SelectionFigureTest, LegLabelsSitOutsideTheRectanglesAwayFromCornersAndEachOther) {
  const FlatSelection s;
  MapFigureOptions o;
  o.plot_size_px = 640;
  o.body_center_W = s.pose.p_W_center;
  for (const LegSelection& leg : s.result.legs) {
    o.candidate_regions_W.push_back(leg.region_corners_W);
    o.candidate_region_labels.emplace_back(LegName(leg.leg));
    o.default_footholds_W.push_back(leg.p_W_default);
  }
  const PlotTransform t = ElevationFigureTransform(s.map, o);
  const std::vector<PixelRect> boxes = ElevationFigureLabelBoxes(s.map, o);
  ASSERT_EQ(boxes.size(), 4u);
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const PixelRect& b = boxes[k];
    EXPECT_TRUE(b.x >= t.area().x && b.right() <= t.area().right() && b.y >= t.area().y &&
                b.bottom() <= t.area().bottom());
    for (const auto& region : o.candidate_regions_W) {
      for (int y = b.y; y <= b.bottom(); ++y) {  // no pixel of the box inside a rectangle
        for (int x = b.x; x <= b.right(); ++x) {
          const Eigen::Vector2d w(t.XAt(x), t.YAt(y));
          bool inside = true;
          for (std::size_t c = 0; c < 4; ++c) {
            const Eigen::Vector2d e = region[(c + 1) % 4] - region[c], d = w - region[c];
            inside = inside && (e.x() * d.y() - e.y() * d.x()) >= -1e-9;
          }
          ASSERT_FALSE(inside) << "label " << k << " pixel " << x << "," << y;
        }
      }
      for (const Eigen::Vector2d& corner : region) {  // 6 px clear of every corner
        const PixelPoint c = t.ToPixel(corner.x(), corner.y());
        EXPECT_FALSE(c.x > b.x - 6 && c.x < b.right() + 6 && c.y > b.y - 6 && c.y < b.bottom() + 6)
            << "label " << k;
      }
    }
    for (std::size_t m = 0; m < k; ++m) {
      const PixelRect& a = boxes[m];
      EXPECT_TRUE(a.right() < b.x || b.right() < a.x || a.bottom() < b.y || b.bottom() < a.y)
          << k << " and " << m;
    }
  }
}

}  // namespace
}  // namespace foothold
