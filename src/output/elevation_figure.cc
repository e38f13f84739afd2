#include "foothold/output/elevation_figure.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "foothold/base/error.h"

namespace foothold {

namespace {

constexpr int kPad = 16;        // Outer margin of the figure [px].
constexpr int kBarWidth = 20;   // Colour-bar gradient width [px].
constexpr int kBarGap = 32;     // Between the map and a colour bar, and between bars [px].
constexpr int kLegendGap = 14;  // Between the x-axis label and the legend [px].
constexpr Rgb kChosenColor = colors::kMagenta;

struct Layout {
  int width{0}, height{0};
  PixelRect plot;
  AxisRange x_range, y_range;
  int i0{0}, i1{0}, j0{0}, j1{0};    // Cells drawn: columns i0 .. i1, rows j0 .. j1.
  std::vector<bool> category_drawn;  // Per class of the category overlay: some cell has it.
  AxesOptions axes;
  bool any_valid{false};
  bool any_invalid{false};
  AxisRange elevation;
  ColorBarOptions elevation_bar;
  PixelRect elevation_bar_rect;
  std::optional<ColorBarOptions> overlay_bar;
  PixelRect overlay_bar_rect;
  std::vector<LegendEntry> legend;
  int legend_columns{1};
  int legend_x{0}, legend_y{0};
  int bar_title_h{0};  // Colour-bar titles above the map's top edge [px].
};

void AddLegend(std::vector<LegendEntry>& legend, std::set<std::string>& seen,
               const LegendEntry& entry) {
  if (entry.name.empty() || !seen.insert(entry.name).second) return;
  legend.push_back(entry);
}

void Validate(const ElevationMap& map, const MapFigureOptions& o) {
  if (map.cols() <= 0 || map.rows() <= 0) {
    std::ostringstream msg;
    msg << "elevation map figure: the map has no cells (" << map.cols() << " x " << map.rows()
        << ").";
    throw InputError(msg.str());
  }
  if (o.plot_size_px < 16 || o.plot_size_px > 8192) {
    std::ostringstream msg;
    msg << "elevation map figure: plot_size_px " << o.plot_size_px << " is not within 16 .. 8192.";
    throw InputError(msg.str());
  }
  if (o.cell_overlay) {
    const std::size_t cells = map.geometry().cell_count();
    if (o.cell_overlay->values.size() != cells) {
      std::ostringstream msg;
      msg << "elevation map figure: the cell overlay has " << o.cell_overlay->values.size()
          << " values but the map has " << cells << " cells.";
      throw InputError(msg.str());
    }
    if (!(o.cell_overlay->max > o.cell_overlay->min)) {
      std::ostringstream msg;
      msg << "elevation map figure: the cell overlay range [" << o.cell_overlay->min << ", "
          << o.cell_overlay->max << "] is empty.";
      throw InputError(msg.str());
    }
  }
  if (!o.candidate_region_labels.empty() &&
      o.candidate_region_labels.size() != o.candidate_regions_W.size()) {
    std::ostringstream msg;
    msg << "elevation map figure: " << o.candidate_region_labels.size()
        << " candidate region labels for " << o.candidate_regions_W.size() << " regions.";
    throw InputError(msg.str());
  }
  if (!o.default_foothold_labels.empty() &&
      o.default_foothold_labels.size() != o.default_footholds_W.size()) {
    std::ostringstream msg;
    msg << "elevation map figure: " << o.default_foothold_labels.size()
        << " default foothold labels for " << o.default_footholds_W.size() << " footholds.";
    throw InputError(msg.str());
  }
  const std::size_t cells = map.geometry().cell_count();
  if (o.cell_colors && o.cell_colors->colors.size() != cells) {
    std::ostringstream msg;
    msg << "elevation map figure: the cell colour overlay has " << o.cell_colors->colors.size()
        << " values but the map has " << cells << " cells.";
    throw InputError(msg.str());
  }
  if (o.cell_categories) {
    const CellCategoryOverlay& c = *o.cell_categories;
    if (c.category.size() != cells) {
      std::ostringstream msg;
      msg << "elevation map figure: the cell category overlay has " << c.category.size()
          << " values but the map has " << cells << " cells.";
      throw InputError(msg.str());
    }
    for (const std::int16_t k : c.category) {
      if (k < -1 || k >= static_cast<int>(c.categories.size())) {
        std::ostringstream msg;
        msg << "elevation map figure: cell category " << k << " is not -1 or one of the "
            << c.categories.size() << " classes.";
        throw InputError(msg.str());
      }
    }
  }
  if (o.window && !(o.window->x.max > o.window->x.min && o.window->y.max > o.window->y.min)) {
    std::ostringstream msg;
    msg << "elevation map figure: the window x [" << o.window->x.min << ", " << o.window->x.max
        << "] y [" << o.window->y.min << ", " << o.window->y.max << "] m is empty.";
    throw InputError(msg.str());
  }
  if (o.elevation_range && !(o.elevation_range->max > o.elevation_range->min)) {
    std::ostringstream msg;
    msg << "elevation map figure: the elevation range [" << o.elevation_range->min << ", "
        << o.elevation_range->max << "] is empty.";
    throw InputError(msg.str());
  }
}

// Cells within this fraction of a cell of a window edge count as outside it (rounding).
constexpr double kWindowSnap = 1e-9;

// The drawn cell range and world extent: the whole map, or the window widened to whole cells
// and clipped to the map.
void SetWindow(const ElevationMap& map, const MapFigureOptions& o, Layout& L) {
  const GridGeometry& g = map.geometry();
  L.i0 = 0;
  L.i1 = g.cols - 1;
  L.j0 = 0;
  L.j1 = g.rows - 1;
  if (o.window) {
    const auto first = [&](double v, double origin) {
      return static_cast<int>(std::floor((v - origin) / g.resolution_m + kWindowSnap));
    };
    const auto last = [&](double v, double origin) {
      return static_cast<int>(std::ceil((v - origin) / g.resolution_m - kWindowSnap)) - 1;
    };
    const double x0 = o.window->x.min, x1 = o.window->x.max;
    const double y0 = o.window->y.min, y1 = o.window->y.max;
    const int i0 = first(x0, g.origin.x()), i1 = last(x1, g.origin.x());
    const int j0 = first(y0, g.origin.y()), j1 = last(y1, g.origin.y());
    if (i1 < 0 || j1 < 0 || i0 >= g.cols || j0 >= g.rows || i1 < i0 || j1 < j0) {
      std::ostringstream msg;
      msg << "elevation map figure: the window x [" << x0 << ", " << x1 << "] y [" << y0 << ", "
          << y1 << "] m misses the map, which covers x [" << g.origin.x() << ", "
          << g.origin.x() + g.cols * g.resolution_m << "] y [" << g.origin.y() << ", "
          << g.origin.y() + g.rows * g.resolution_m << "] m.";
      throw InputError(msg.str());
    }
    L.i0 = std::max(i0, 0);
    L.i1 = std::min(i1, g.cols - 1);
    L.j0 = std::max(j0, 0);
    L.j1 = std::min(j1, g.rows - 1);
  }
  L.x_range = {g.origin.x() + L.i0 * g.resolution_m, g.origin.x() + (L.i1 + 1) * g.resolution_m};
  L.y_range = {g.origin.y() + L.j0 * g.resolution_m, g.origin.y() + (L.j1 + 1) * g.resolution_m};
}

std::optional<std::pair<double, double>> WindowElevationRange(const ElevationMap& map,
                                                              const Layout& L) {
  std::optional<std::pair<double, double>> range;
  for (int j = L.j0; j <= L.j1; ++j) {
    for (int i = L.i0; i <= L.i1; ++i) {
      const auto z = map.elevation({i, j});
      if (!z) continue;
      if (!range) range = std::pair<double, double>{*z, *z};
      range->first = std::min(range->first, *z);
      range->second = std::max(range->second, *z);
    }
  }
  return range;
}

// The colour of cell `k` (linear index) before hatching, top layer first: its class, its
// colour overlay, its scalar overlay, its elevation; nullopt when none paints it. Sets
// *category to the class index (or -1).
std::optional<Rgb> CellFill(const ElevationMap& map, const MapFigureOptions& o,
                            const AxisRange& elevation, std::size_t k, int* category) {
  *category = o.cell_categories ? o.cell_categories->category[k] : -1;
  if (*category >= 0) {
    return o.cell_categories->categories[static_cast<std::size_t>(*category)].color;
  }
  if (o.cell_colors && o.cell_colors->colors[k]) return *o.cell_colors->colors[k];
  if (o.cell_overlay && std::isfinite(o.cell_overlay->values[k])) {
    return ColorMapRange(o.cell_overlay->values[k], o.cell_overlay->min, o.cell_overlay->max,
                         o.cell_overlay->kind);
  }
  if (!o.draw_elevation || map.all_moments()[k].count == 0) return std::nullopt;
  const GridGeometry& g = map.geometry();
  const CellIndex c{static_cast<int>(k % static_cast<std::size_t>(g.cols)),
                    static_cast<int>(k / static_cast<std::size_t>(g.cols))};
  return ColorMapRange(*map.elevation(c), elevation.min, elevation.max, o.elevation_colors);
}

// Which drawn cells stay in kInvalidColor and which classes appear, for the legend.
void ScanDrawnCells(const ElevationMap& map, const MapFigureOptions& o, Layout& L) {
  const GridGeometry& g = map.geometry();
  if (o.cell_categories) L.category_drawn.assign(o.cell_categories->categories.size(), false);
  for (int j = L.j0; j <= L.j1; ++j) {
    for (int i = L.i0; i <= L.i1; ++i) {
      int category = -1;
      const std::size_t k = g.Linear({i, j});
      if (!CellFill(map, o, L.elevation, k, &category)) L.any_invalid = true;
      if (category >= 0) L.category_drawn[static_cast<std::size_t>(category)] = true;
    }
  }
}

// The elevation colour range over the drawn cells (or the option's), and the colour bars of the
// elevation and of the cell overlay.
void SetColorBars(const ElevationMap& map, const MapFigureOptions& o, Layout& L) {
  const FigureStyle& style = o.style;
  const auto range = WindowElevationRange(map, L);
  L.any_valid = o.draw_elevation && range.has_value();
  if (o.elevation_range) {
    L.elevation = *o.elevation_range;
  } else if (range) {
    L.elevation = {range->first, range->second};
    if (!(L.elevation.max > L.elevation.min)) {
      L.elevation = {range->first - 0.005, range->first + 0.005};
    }
  }
  L.elevation_bar = {L.elevation.min, L.elevation.max,  o.elevation_colors,
                     "elevation [m]", style.label_size, style.text_color};
  if (o.cell_overlay) {
    L.overlay_bar =
        ColorBarOptions{o.cell_overlay->min,   o.cell_overlay->max, o.cell_overlay->kind,
                        o.cell_overlay->title, style.label_size,    style.text_color};
  }
}

// Places the map's plot area of w x h px below the titles, right of the y axis' margin
// margin_left_px, and the colour bars right of it; sets the figure's width [px].
void PlaceMapAndBars(const MapFigureOptions& o, int margin_left_px, int w, int h, Layout& L) {
  const FigureStyle& style = o.style;
  const int title_h = o.title.empty() ? 0 : TextHeight(o.title, style.title_size) + 12;
  int bar_title_h = L.any_valid ? ColorBarTitleHeight(L.elevation_bar) : 0;
  if (L.overlay_bar) bar_title_h = std::max(bar_title_h, ColorBarTitleHeight(*L.overlay_bar));
  L.bar_title_h = bar_title_h;
  const int top = kPad + title_h + bar_title_h + 8;
  const int left = kPad + margin_left_px;
  L.plot = {left, top, w, h};

  int right = left + w;
  if (L.any_valid) {
    L.elevation_bar_rect = {right + kBarGap, top, kBarWidth, h};
    right = L.elevation_bar_rect.x + ColorBarWidth(L.elevation_bar, kBarWidth, h);
  }
  if (L.overlay_bar) {
    L.overlay_bar_rect = {right + kBarGap, top, kBarWidth, h};
    right = L.overlay_bar_rect.x + ColorBarWidth(*L.overlay_bar, kBarWidth, h);
  }
  L.width = right + kPad;
}

// The figure title is centred over the map: shifts the map and the bars right and widens the
// figure [px] where the title would not fit.
void FitTitle(const MapFigureOptions& o, Layout& L) {
  const int w = L.plot.width;
  const int title_w = TextWidth(o.title, o.style.title_size);
  const int title_left = L.plot.x + w / 2 - title_w / 2;
  if (title_left < kPad) {
    const int shift = kPad - title_left;
    L.plot.x += shift;
    if (L.any_valid) L.elevation_bar_rect.x += shift;
    if (L.overlay_bar) L.overlay_bar_rect.x += shift;
    L.width += shift;
  }
  L.width = std::max(L.width, L.plot.x + w / 2 + title_w / 2 + kPad);
}

// The legend's entries: one per kind of thing drawn.
void CollectLegend(const ElevationMap& map, const MapFigureOptions& o, Layout& L) {
  std::set<std::string> seen;
  ScanDrawnCells(map, o, L);
  if (L.any_invalid) {
    AddLegend(L.legend, seen, {o.invalid_legend, kInvalidColor, LegendEntry::Symbol::kFilledBox});
  }
  for (std::size_t k = 0; k < L.category_drawn.size(); ++k) {
    if (!L.category_drawn[k]) continue;
    const CellCategory& c = o.cell_categories->categories[k];
    LegendEntry entry{c.name, c.color, LegendEntry::Symbol::kFilledBox};
    entry.hatch = c.hatch;
    AddLegend(L.legend, seen, entry);
  }
  if (o.body_center_W) {
    AddLegend(L.legend, seen,
              {"body centre", colors::kGreen, LegendEntry::Symbol::kMarker, MarkerShape::kRing});
  }
  if (o.body_center_W && o.heading_rad) {
    AddLegend(L.legend, seen, {"heading", colors::kGreen, LegendEntry::Symbol::kArrow});
  }
  if (!o.default_footholds_W.empty()) {
    AddLegend(L.legend, seen,
              {"default foothold", colors::kRed, LegendEntry::Symbol::kMarker, MarkerShape::kDot});
  }
  if (!o.candidate_regions_W.empty()) {
    AddLegend(L.legend, seen, {"candidate region", colors::kRed, LegendEntry::Symbol::kBox});
  }
  if (!o.chosen_footholds_W.empty()) {
    AddLegend(L.legend, seen,
              {"chosen foothold", kChosenColor, LegendEntry::Symbol::kMarker,
               MarkerShape::kHollowDiamond});
  }
  for (const MapPolygonOverlay& p : o.polygons) {
    AddLegend(L.legend, seen, {p.legend, p.color, LegendEntry::Symbol::kBox});
  }
  for (const MapArrowOverlay& a : o.arrows) {
    AddLegend(L.legend, seen, {a.legend, a.color, LegendEntry::Symbol::kArrow});
  }
  for (const MapPointOverlay& p : o.points) {
    AddLegend(L.legend, seen, {p.legend, p.color, LegendEntry::Symbol::kMarker, p.shape});
  }
}

// Places the legend (if any) centred under the map, below the x axis' margin margin_bottom_px,
// in as many columns as fit, and sets the figure's height [px].
void PlaceLegend(const FigureStyle& style, int margin_bottom_px, Layout& L) {
  const int w = L.plot.width;
  int bottom = L.plot.y + L.plot.height + margin_bottom_px;
  if (!L.legend.empty()) {
    L.legend_columns = LegendColumnsToFit(L.legend, L.width - 2 * kPad, style);
    const auto [lw, lh] = LegendSize(L.legend, L.legend_columns, style);
    L.width = std::max(L.width, lw + 2 * kPad);
    L.legend_x = std::max(kPad, L.plot.x + w / 2 - lw / 2);
    if (L.legend_x + lw > L.width - kPad) L.legend_x = L.width - kPad - lw;
    L.legend_y = bottom + kLegendGap;
    bottom = L.legend_y + lh;
  }
  L.height = bottom + kPad;
}

Layout ComputeLayout(const ElevationMap& map, const MapFigureOptions& o) {
  Validate(map, o);
  Layout L;
  SetWindow(map, o, L);
  const double longest = std::max(L.x_range.span(), L.y_range.span());
  const double scale = o.plot_size_px / longest;  // [px / m], equal on both axes
  const int w = std::max(1, static_cast<int>(std::lround(L.x_range.span() * scale)));
  const int h = std::max(1, static_cast<int>(std::lround(L.y_range.span() * scale)));
  L.axes.x_label = "x [m]";
  L.axes.y_label = "y [m]";
  const AxesMargins margins = ComputeAxesMargins(L.y_range, h, L.axes, o.style);
  SetColorBars(map, o, L);
  PlaceMapAndBars(o, margins.left, w, h, L);
  if (!o.title.empty()) FitTitle(o, L);
  if (o.legend) CollectLegend(map, o, L);
  PlaceLegend(o.style, margins.bottom, L);
  return L;
}

PixelPoint ToPixel(const PlotTransform& t, const Eigen::Vector2d& p_W) {
  return t.ToPixel(p_W.x(), p_W.y());
}

std::vector<PixelPoint> ToPixels(const PlotTransform& t, std::span<const Eigen::Vector2d> p_W) {
  std::vector<PixelPoint> pixels;
  for (const Eigen::Vector2d& p : p_W) pixels.push_back(ToPixel(t, p));
  return pixels;
}

void DrawOutlineWithHalo(Canvas& canvas, std::span<const PixelPoint> corners, Rgb color,
                         double thickness) {
  canvas.DrawPolygon(corners, colors::kWhite, thickness + 2.0);
  canvas.DrawPolygon(corners, color, thickness);
}

// True when the convex polygons a and b overlap (no separating axis among both polygons' edge
// normals; touching counts as apart).
bool ConvexOverlap(std::span<const PixelPoint> a, std::span<const PixelPoint> b) {
  const auto separated_along_edges_of = [](std::span<const PixelPoint> p,
                                           std::span<const PixelPoint> q) {
    for (std::size_t k = 0; k < p.size(); ++k) {
      const PixelPoint& u = p[k];
      const PixelPoint& v = p[(k + 1) % p.size()];
      const double nx = v.y - u.y, ny = u.x - v.x;
      double p_lo = 1e300, p_hi = -1e300, q_lo = 1e300, q_hi = -1e300;
      for (const PixelPoint& c : p) {
        p_lo = std::min(p_lo, c.x * nx + c.y * ny);
        p_hi = std::max(p_hi, c.x * nx + c.y * ny);
      }
      for (const PixelPoint& c : q) {
        q_lo = std::min(q_lo, c.x * nx + c.y * ny);
        q_hi = std::max(q_hi, c.x * nx + c.y * ny);
      }
      if (p_hi <= q_lo || q_hi <= p_lo) return true;
    }
    return false;
  };
  return !separated_along_edges_of(a, b) && !separated_along_edges_of(b, a);
}

std::array<PixelPoint, 4> BoxCorners(const PixelRect& b) {
  const double x0 = b.x - 0.5, y0 = b.y - 0.5, x1 = b.x + b.width - 0.5, y1 = b.y + b.height - 0.5;
  return {PixelPoint{x0, y0}, PixelPoint{x1, y0}, PixelPoint{x1, y1}, PixelPoint{x0, y1}};
}

bool Inside(const PixelRect& b, const PixelRect& bounds) {
  return b.x >= bounds.x && b.y >= bounds.y && b.right() <= bounds.right() &&
         b.bottom() <= bounds.bottom();
}

// Shifts p so that its box lies inside `bounds` (its top-left corner kept inside when the text
// is larger than `bounds`).
void ShiftInside(LabelPlacement& p, const PixelRect& bounds) {
  int dx = std::min(0, bounds.right() - p.box.right());
  int dy = std::min(0, bounds.bottom() - p.box.bottom());
  dx = std::max(dx, bounds.x - p.box.x);
  dy = std::max(dy, bounds.y - p.box.y);
  p.x += dx;
  p.y += dy;
  p.box.x += dx;
  p.box.y += dy;
}

// Every label of `o` placed inside the map area (figure pixels `L.plot`): the region labels
// outside their regions, clear of the regions and of each other, then the marker labels.
std::vector<std::pair<LabelPlacement, std::string>> PlaceLabels(const Layout& L,
                                                                const MapFigureOptions& o) {
  const PlotTransform t(L.plot, L.x_range, L.y_range);
  std::vector<std::vector<PixelPoint>> regions;
  for (const auto& region : o.candidate_regions_W) regions.push_back(ToPixels(t, region));
  const PixelPoint body =
      o.body_center_W ? ToPixel(t, *o.body_center_W)
                      : PixelPoint{L.plot.x + L.plot.width / 2.0, L.plot.y + L.plot.height / 2.0};
  std::vector<std::pair<LabelPlacement, std::string>> labels;
  std::vector<PixelRect> taken;
  const auto add = [&](LabelPlacement p, const std::string& text) {
    taken.push_back(p.box);
    labels.emplace_back(std::move(p), text);
  };
  for (std::size_t k = 0; k < o.candidate_region_labels.size(); ++k) {
    if (o.candidate_region_labels[k].empty()) continue;
    add(PlaceRegionLabel(regions[k], body, 5.0, o.candidate_region_labels[k], L.plot, regions,
                         taken, o.style),
        o.candidate_region_labels[k]);
  }
  for (std::size_t k = 0; k < o.default_foothold_labels.size(); ++k) {
    if (o.default_foothold_labels[k].empty()) continue;
    add(PlaceMarkerLabel(ToPixel(t, o.default_footholds_W[k]), 8.0, o.default_foothold_labels[k],
                         L.plot, o.style),
        o.default_foothold_labels[k]);
  }
  for (const MapPointOverlay& p : o.points) {
    if (p.text.empty()) continue;
    add(PlaceMarkerLabel(ToPixel(t, p.p_W), p.radius_px, p.text, L.plot, o.style), p.text);
  }
  return labels;
}

// One pixel per drawn cell (row 0 the window's top row j1) in its fill, kInvalidColor where
// nothing paints it; and per hatched class, the boxes of its cells in figure pixels.
struct CellPicture {
  Image raster;
  std::vector<std::pair<Rgb, std::vector<PixelBox>>> hatches;
};

CellPicture PaintCells(const ElevationMap& map, const MapFigureOptions& o, const Layout& L,
                       const PlotTransform& t) {
  const GridGeometry& g = map.geometry();
  CellPicture picture{Image(L.i1 - L.i0 + 1, L.j1 - L.j0 + 1, kInvalidColor), {}};
  std::vector<std::vector<PixelBox>> hatched(
      o.cell_categories ? o.cell_categories->categories.size() : 0);
  for (int j = L.j0; j <= L.j1; ++j) {
    for (int i = L.i0; i <= L.i1; ++i) {
      int category = -1;
      const auto fill = CellFill(map, o, L.elevation, g.Linear({i, j}), &category);
      if (!fill) continue;
      picture.raster.SetPixel(i - L.i0, L.j1 - j, *fill);
      if (category < 0 || !o.cell_categories->categories[static_cast<std::size_t>(category)].hatch)
        continue;
      const double x0 = g.origin.x() + i * g.resolution_m, y0 = g.origin.y() + j * g.resolution_m;
      const PixelPoint a = t.ToPixel(x0, y0 + g.resolution_m);
      const PixelPoint b = t.ToPixel(x0 + g.resolution_m, y0);
      hatched[static_cast<std::size_t>(category)].push_back({a.x, a.y, b.x, b.y});
    }
  }
  for (std::size_t k = 0; k < hatched.size(); ++k) {
    if (!hatched[k].empty()) {
      picture.hatches.emplace_back(*o.cell_categories->categories[k].hatch, std::move(hatched[k]));
    }
  }
  return picture;
}

// The overlays in the map area, back to front: regions, polygons, arrows, chosen footholds,
// default footholds, body centre, extra points, labels.
void DrawOverlays(Canvas& canvas, const Layout& L, const MapFigureOptions& o,
                  const PlotTransform& t) {
  for (const auto& region : o.candidate_regions_W) {
    DrawOutlineWithHalo(canvas, ToPixels(t, region), colors::kRed, 2.0);
  }
  for (const MapPolygonOverlay& p : o.polygons) {
    DrawOutlineWithHalo(canvas, ToPixels(t, p.corners_W), p.color, p.thickness_px);
  }
  if (o.body_center_W && o.heading_rad) {
    const Eigen::Vector2d tip =
        *o.body_center_W + o.heading_arrow_length_m *
                               Eigen::Vector2d(std::cos(*o.heading_rad), std::sin(*o.heading_rad));
    canvas.DrawArrow(ToPixel(t, *o.body_center_W), ToPixel(t, tip), colors::kGreen, 3.0, 14.0);
  }
  for (const MapArrowOverlay& a : o.arrows) {
    canvas.DrawArrow(ToPixel(t, a.from_W), ToPixel(t, a.to_W), a.color, a.thickness_px,
                     4.0 * a.thickness_px + 2.0);
  }
  // The chosen foothold's hollow diamond (inner radius 8 px) before the default's dot (5 px):
  // the dot stays whole at any distance and the larger outline is never covered.
  for (const Eigen::Vector2d& p : o.chosen_footholds_W) {
    DrawMarker(canvas, ToPixel(t, p), MarkerShape::kHollowDiamond, kChosenColor, 11.0, 3.0);
  }
  for (const Eigen::Vector2d& p : o.default_footholds_W) {
    DrawMarker(canvas, ToPixel(t, p), MarkerShape::kDot, colors::kRed, 5.0);
  }
  if (o.body_center_W) {
    const PixelPoint c = ToPixel(t, *o.body_center_W);
    canvas.DrawCircle(c, 9.0, colors::kWhite, 5.0);
    canvas.DrawCircle(c, 9.0, colors::kGreen, 3.0);
  }
  for (const MapPointOverlay& p : o.points) {
    DrawMarker(canvas, ToPixel(t, p.p_W), p.shape, p.color, p.radius_px);
  }
  for (const auto& [p, text] : PlaceLabels(L, o)) {
    canvas.DrawText(p.x, p.y, text, colors::kBlack, p.style);
  }
}

}  // namespace

LabelPlacement PlaceMarkerLabel(PixelPoint at, double offset_px, const std::string& text,
                                const PixelRect& bounds, const FigureStyle& style) {
  // Up-left first, then up-right, down-left, down-right: (align, baseline, sign x, sign y).
  struct Corner {
    TextAlign align;
    TextBaseline baseline;
    double sx, sy;
  };
  constexpr std::array<Corner, 4> kCorners{{{TextAlign::kRight, TextBaseline::kBottom, -1, -1},
                                            {TextAlign::kLeft, TextBaseline::kBottom, 1, -1},
                                            {TextAlign::kRight, TextBaseline::kTop, -1, 1},
                                            {TextAlign::kLeft, TextBaseline::kTop, 1, 1}}};
  const auto place = [&](const Corner& c) {
    LabelPlacement p;
    p.x = static_cast<int>(std::lround(at.x + c.sx * offset_px));
    p.y = static_cast<int>(std::lround(at.y + c.sy * offset_px));
    p.style = {style.label_size, c.align, c.baseline, false, colors::kWhite};
    p.box = TextBounds(p.x, p.y, text, p.style);
    return p;
  };
  for (const Corner& c : kCorners) {
    const LabelPlacement p = place(c);
    if (Inside(p.box, bounds)) return p;
  }
  LabelPlacement p = place(kCorners[0]);
  ShiftInside(p, bounds);
  return p;
}

LabelPlacement PlaceRegionLabel(std::span<const PixelPoint> region, PixelPoint away_from,
                                double gap_px, const std::string& text, const PixelRect& bounds,
                                const std::vector<std::vector<PixelPoint>>& obstacles,
                                const std::vector<PixelRect>& taken, const FigureStyle& style) {
  const TextStyle text_style{style.label_size, TextAlign::kCenter, TextBaseline::kMiddle, false,
                             colors::kWhite};
  const PixelRect size = TextBounds(0.0, 0.0, text, text_style);
  // One place per side: beyond its middle along its outward normal, the text's half extent
  // along that normal plus the gap out.
  struct Place {
    double outwardness;
    LabelPlacement p;
  };
  std::vector<Place> places;
  double cx = 0.0, cy = 0.0;
  for (const PixelPoint& c : region) cx += c.x / region.size(), cy += c.y / region.size();
  for (std::size_t k = 0; k < region.size(); ++k) {
    const PixelPoint& u = region[k];
    const PixelPoint& v = region[(k + 1) % region.size()];
    const PixelPoint mid{(u.x + v.x) / 2.0, (u.y + v.y) / 2.0};
    double nx = mid.x - cx, ny = mid.y - cy;
    const double len = std::hypot(nx, ny);
    if (!(len > 0.0)) continue;
    nx /= len;
    ny /= len;
    const double reach = gap_px + (std::abs(nx) * size.width + std::abs(ny) * size.height) / 2.0;
    LabelPlacement p;
    p.x = static_cast<int>(std::lround(mid.x + nx * reach));
    p.y = static_cast<int>(std::lround(mid.y + ny * reach));
    p.style = text_style;
    p.box = TextBounds(p.x, p.y, text, text_style);
    places.push_back({nx * (cx - away_from.x) + ny * (cy - away_from.y), p});
  }
  FOOTHOLD_CHECK(!places.empty(), "a region label '" << text << "' for a region of no extent");
  std::stable_sort(places.begin(), places.end(),
                   [](const Place& a, const Place& b) { return a.outwardness > b.outwardness; });
  const auto clear = [&](const PixelRect& box) {
    const std::array<PixelPoint, 4> corners = BoxCorners(box);
    for (const auto& polygon : obstacles) {
      if (ConvexOverlap(corners, polygon)) return false;
    }
    for (const PixelRect& other : taken) {
      if (ConvexOverlap(corners, BoxCorners(other))) return false;
    }
    return true;
  };
  for (const Place& place : places) {
    if (Inside(place.p.box, bounds) && clear(place.p.box)) return place.p;
  }
  for (const Place& place : places) {
    if (Inside(place.p.box, bounds)) return place.p;
  }
  LabelPlacement p = places.front().p;
  ShiftInside(p, bounds);
  return p;
}

std::vector<PixelRect> ElevationFigureLabelBoxes(const ElevationMap& map,
                                                 const MapFigureOptions& options) {
  const Layout L = ComputeLayout(map, options);
  std::vector<PixelRect> boxes;
  for (const auto& [p, text] : PlaceLabels(L, options)) boxes.push_back(p.box);
  return boxes;
}

PlotTransform ElevationFigureTransform(const ElevationMap& map, const MapFigureOptions& options) {
  const Layout L = ComputeLayout(map, options);
  return PlotTransform(L.plot, L.x_range, L.y_range);
}

Figure RenderElevationMapFigure(const ElevationMap& map, const MapFigureOptions& o) {
  const Layout L = ComputeLayout(map, o);
  const PlotTransform t(L.plot, L.x_range, L.y_range);
  Canvas canvas(L.width, L.height, o.style.background);
  canvas.PushClip(L.plot);
  const CellPicture cells = PaintCells(map, o, L, t);
  canvas.DrawRaster(cells.raster, {L.plot.x - 0.5, L.plot.y - 0.5, L.plot.x + L.plot.width - 0.5,
                                   L.plot.y + L.plot.height - 0.5});
  for (const auto& [color, boxes] : cells.hatches) canvas.Hatch(boxes, color);
  DrawOverlays(canvas, L, o, t);
  canvas.PopClip();
  DrawAxes(canvas, t, L.axes, o.style);
  DrawTitle(canvas, L.plot, o.title, o.style, 8 + L.bar_title_h);
  if (L.any_valid) DrawColorBar(canvas, L.elevation_bar_rect, L.elevation_bar);
  if (L.overlay_bar) DrawColorBar(canvas, L.overlay_bar_rect, *L.overlay_bar);
  DrawLegend(canvas, L.legend_x, L.legend_y, L.legend, L.legend_columns, o.style);
  return canvas.Finish();
}

}  // namespace foothold
