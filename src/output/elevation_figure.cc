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
  L.elevation_bar = {L.elevation.min, L.elevation.max,   o.elevation_colors,
                     "elevation [m]", style.label_scale, style.text_color};
  if (o.cell_overlay) {
    L.overlay_bar =
        ColorBarOptions{o.cell_overlay->min,   o.cell_overlay->max, o.cell_overlay->kind,
                        o.cell_overlay->title, style.label_scale,   style.text_color};
  }
}

// Places the map's plot area of w x h px below the titles, right of the y axis' margin
// margin_left_px, and the colour bars right of it; sets the figure's width [px].
void PlaceMapAndBars(const MapFigureOptions& o, int margin_left_px, int w, int h, Layout& L) {
  const FigureStyle& style = o.style;
  const int title_h =
      o.title.empty() ? 0 : Image::TextHeight(o.title, style.title_scale) + 4 * style.title_scale;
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
  const int title_w = Image::TextWidth(o.title, o.style.title_scale);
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
    AddLegend(
        L.legend, seen,
        {"chosen foothold", kChosenColor, LegendEntry::Symbol::kMarker, MarkerShape::kDiamond});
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

PixelPoint ToLocal(const PlotTransform& t, const Eigen::Vector2d& p_W) {
  return t.ToPixel(p_W.x(), p_W.y());
}

void DrawOutlineWithHalo(Image& image, std::span<const PixelPoint> corners, Rgb color,
                         double thickness) {
  image.DrawPolygon(corners, colors::kWhite, thickness + 2.0);
  image.DrawPolygon(corners, color, thickness);
}

// The marker labels of `o` placed inside the map area, in its local pixels.
std::vector<std::pair<LabelPlacement, std::string>> PlaceLabels(const Layout& L,
                                                                const MapFigureOptions& o) {
  const PixelRect bounds{0, 0, L.plot.width, L.plot.height};
  const PlotTransform local(bounds, L.x_range, L.y_range);
  std::vector<std::pair<LabelPlacement, std::string>> labels;
  const auto add = [&](const Eigen::Vector2d& p_W, double offset_px, const std::string& text) {
    if (text.empty()) return;
    labels.emplace_back(PlaceMarkerLabel(ToLocal(local, p_W), offset_px, text, bounds, o.style),
                        text);
  };
  for (std::size_t k = 0; k < o.default_foothold_labels.size(); ++k) {
    add(o.default_footholds_W[k], 8.0, o.default_foothold_labels[k]);
  }
  for (const MapPointOverlay& p : o.points) add(p.p_W, p.radius_px, p.text);
  return labels;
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
    p.style = {style.label_scale, c.align, c.baseline, false, colors::kWhite};
    p.box = Image::TextBounds(p.x, p.y, text, p.style);
    return p;
  };
  const auto inside = [&](const PixelRect& b) {
    return b.x >= bounds.x && b.y >= bounds.y && b.right() <= bounds.right() &&
           b.bottom() <= bounds.bottom();
  };
  for (const Corner& c : kCorners) {
    const LabelPlacement p = place(c);
    if (inside(p.box)) return p;
  }
  LabelPlacement p = place(kCorners[0]);
  // Shift right/down past the far edges first, then left/up so the top-left stays inside.
  int dx = std::min(0, bounds.right() - p.box.right());
  int dy = std::min(0, bounds.bottom() - p.box.bottom());
  dx = std::max(dx, bounds.x - p.box.x);
  dy = std::max(dy, bounds.y - p.box.y);
  p.x += dx;
  p.y += dy;
  p.box.x += dx;
  p.box.y += dy;
  return p;
}

std::vector<PixelRect> ElevationFigureLabelBoxes(const ElevationMap& map,
                                                 const MapFigureOptions& options) {
  const Layout L = ComputeLayout(map, options);
  std::vector<PixelRect> boxes;
  for (const auto& [p, text] : PlaceLabels(L, options)) {
    boxes.push_back({p.box.x + L.plot.x, p.box.y + L.plot.y, p.box.width, p.box.height});
  }
  return boxes;
}

PlotTransform ElevationFigureTransform(const ElevationMap& map, const MapFigureOptions& options) {
  const Layout L = ComputeLayout(map, options);
  return PlotTransform(L.plot, L.x_range, L.y_range);
}

Image RenderElevationMapFigure(const ElevationMap& map, const MapFigureOptions& o) {
  const Layout L = ComputeLayout(map, o);
  const FigureStyle& style = o.style;
  const GridGeometry& g = map.geometry();

  // The map area is drawn in its own image so overlays are clipped to it.
  Image plot(L.plot.width, L.plot.height, kInvalidColor);
  const PlotTransform local({0, 0, L.plot.width, L.plot.height}, L.x_range, L.y_range);
  for (int py = 0; py < plot.height(); ++py) {
    const double y = local.YAt(py);
    for (int px = 0; px < plot.width(); ++px) {
      CellIndex c = g.UncheckedCellAt({local.XAt(px), y});
      // Pixel centres lie inside the window; only rounding at its far edge can step outside.
      c.i = std::clamp(c.i, L.i0, L.i1);
      c.j = std::clamp(c.j, L.j0, L.j1);
      int category = -1;
      const auto fill = CellFill(map, o, L.elevation, g.Linear(c), &category);
      if (!fill) continue;
      const auto& hatch =
          category >= 0 ? o.cell_categories->categories[static_cast<std::size_t>(category)].hatch
                        : std::nullopt;
      plot.SetPixel(px, py, hatch && HatchPixel(px, py) ? *hatch : *fill);
    }
  }

  // Overlays, back to front.
  for (const auto& region : o.candidate_regions_W) {
    std::array<PixelPoint, 4> corners;
    for (std::size_t k = 0; k < 4; ++k) corners[k] = ToLocal(local, region[k]);
    DrawOutlineWithHalo(plot, corners, colors::kRed, 2.0);
  }
  for (const MapPolygonOverlay& p : o.polygons) {
    std::vector<PixelPoint> corners;
    for (const Eigen::Vector2d& c : p.corners_W) corners.push_back(ToLocal(local, c));
    DrawOutlineWithHalo(plot, corners, p.color, p.thickness_px);
  }
  if (o.body_center_W && o.heading_rad) {
    const Eigen::Vector2d tip =
        *o.body_center_W + o.heading_arrow_length_m *
                               Eigen::Vector2d(std::cos(*o.heading_rad), std::sin(*o.heading_rad));
    plot.DrawArrow(ToLocal(local, *o.body_center_W), ToLocal(local, tip), colors::kGreen, 3.0,
                   14.0);
  }
  for (const MapArrowOverlay& a : o.arrows) {
    plot.DrawArrow(ToLocal(local, a.from_W), ToLocal(local, a.to_W), a.color, a.thickness_px,
                   4.0 * a.thickness_px + 2.0);
  }
  for (const auto& [p, text] : PlaceLabels(L, o)) {
    plot.DrawText(p.x, p.y, text, colors::kBlack, p.style);
  }
  for (const Eigen::Vector2d& p : o.default_footholds_W) {
    DrawMarker(plot, ToLocal(local, p), MarkerShape::kDot, colors::kRed, 6.0);
  }
  for (const Eigen::Vector2d& p : o.chosen_footholds_W) {
    DrawMarker(plot, ToLocal(local, p), MarkerShape::kDiamond, kChosenColor, 9.0);
  }
  if (o.body_center_W) {
    const PixelPoint c = ToLocal(local, *o.body_center_W);
    plot.DrawCircle(c, 9.0, colors::kWhite, 5.0);
    plot.DrawCircle(c, 9.0, colors::kGreen, 3.0);
  }
  for (const MapPointOverlay& p : o.points) {
    DrawMarker(plot, ToLocal(local, p.p_W), p.shape, p.color, p.radius_px);
  }

  Image figure(L.width, L.height, style.background);
  for (int py = 0; py < plot.height(); ++py) {
    for (int px = 0; px < plot.width(); ++px) {
      figure.SetPixel(L.plot.x + px, L.plot.y + py, plot.pixel(px, py));
    }
  }
  const PlotTransform t(L.plot, L.x_range, L.y_range);
  DrawAxes(figure, t, L.axes, style);
  DrawTitle(figure, L.plot, o.title, style, 8 + L.bar_title_h);
  if (L.any_valid) DrawColorBar(figure, L.elevation_bar_rect, L.elevation_bar);
  if (L.overlay_bar) DrawColorBar(figure, L.overlay_bar_rect, *L.overlay_bar);
  DrawLegend(figure, L.legend_x, L.legend_y, L.legend, L.legend_columns, style);
  return figure;
}

}  // namespace foothold
