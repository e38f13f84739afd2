#include "foothold/report/elevation_figure.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "foothold/core/error.h"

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
  if (o.elevation_range && !(o.elevation_range->max > o.elevation_range->min)) {
    std::ostringstream msg;
    msg << "elevation map figure: the elevation range [" << o.elevation_range->min << ", "
        << o.elevation_range->max << "] is empty.";
    throw InputError(msg.str());
  }
}

Layout ComputeLayout(const ElevationMap& map, const MapFigureOptions& o) {
  Validate(map, o);
  Layout L;
  const GridGeometry& g = map.geometry();
  L.x_range = {g.origin.x(), g.origin.x() + g.cols * g.resolution};
  L.y_range = {g.origin.y(), g.origin.y() + g.rows * g.resolution};
  const double longest = std::max(L.x_range.span(), L.y_range.span());
  const double scale = o.plot_size_px / longest;  // [px / m], equal on both axes
  const int w = std::max(1, static_cast<int>(std::lround(L.x_range.span() * scale)));
  const int h = std::max(1, static_cast<int>(std::lround(L.y_range.span() * scale)));

  L.axes.x_label = "x [m]";
  L.axes.y_label = "y [m]";
  const FigureStyle& style = o.style;
  const AxesMargins margins = ComputeAxesMargins(L.y_range, h, L.axes, style);

  // Elevation colour range.
  const auto range = map.ElevationRange();
  L.any_valid = range.has_value();
  L.any_invalid = map.valid_cell_count() < g.cell_count();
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

  const int title_h =
      o.title.empty() ? 0 : Image::TextHeight(o.title, style.title_scale) + 4 * style.title_scale;
  int bar_title_h = L.any_valid ? ColorBarTitleHeight(L.elevation_bar) : 0;
  if (L.overlay_bar) bar_title_h = std::max(bar_title_h, ColorBarTitleHeight(*L.overlay_bar));
  L.bar_title_h = bar_title_h;
  const int top = kPad + title_h + bar_title_h + 8;
  const int left = kPad + margins.left;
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
  // The figure title is centred over the map; widen the figure if it would not fit.
  if (!o.title.empty()) {
    const int title_w = Image::TextWidth(o.title, style.title_scale);
    const int title_left = left + w / 2 - title_w / 2;
    if (title_left < kPad) {
      const int shift = kPad - title_left;
      L.plot.x += shift;
      if (L.any_valid) L.elevation_bar_rect.x += shift;
      if (L.overlay_bar) L.overlay_bar_rect.x += shift;
      L.width += shift;
    }
    L.width = std::max(L.width, L.plot.x + w / 2 + title_w / 2 + kPad);
  }

  // Legend: one entry per kind of thing drawn.
  if (o.legend) {
    std::set<std::string> seen;
    if (L.any_invalid) {
      AddLegend(L.legend, seen, {"no data", kInvalidColor, LegendEntry::Symbol::kFilledBox});
    }
    if (o.body_center_W) {
      AddLegend(L.legend, seen,
                {"body centre", colors::kGreen, LegendEntry::Symbol::kMarker, MarkerShape::kRing});
    }
    if (o.body_center_W && o.heading_rad) {
      AddLegend(L.legend, seen, {"heading", colors::kGreen, LegendEntry::Symbol::kArrow});
    }
    if (!o.default_footholds_W.empty()) {
      AddLegend(
          L.legend, seen,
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
  int bottom = L.plot.y + h + margins.bottom;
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

/// Text up and to the left of a marker (chosen footholds and headings tend to lie ahead, to the
/// right), with a white outline so it reads on any colour.
void DrawLabel(Image& image, PixelPoint at, double offset_px, const std::string& text,
               const FigureStyle& style) {
  if (text.empty()) return;
  const int x = static_cast<int>(std::lround(at.x - offset_px));
  const int y = static_cast<int>(std::lround(at.y - offset_px));
  image.DrawText(
      x, y, text, colors::kBlack,
      {style.label_scale, TextAlign::kRight, TextBaseline::kBottom, false, colors::kWhite});
}

}  // namespace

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
  const std::vector<CellMoments>& cells = map.all_moments();
  for (int py = 0; py < plot.height(); ++py) {
    const double y = local.YAt(py);
    for (int px = 0; px < plot.width(); ++px) {
      CellIndex c = g.UncheckedCellAt({local.XAt(px), y});
      // Pixel centres lie inside the grid; only rounding at its far edge can step outside.
      c.i = std::clamp(c.i, 0, g.cols - 1);
      c.j = std::clamp(c.j, 0, g.rows - 1);
      const std::size_t k = g.Linear(c);
      if (o.cell_overlay && std::isfinite(o.cell_overlay->values[k])) {
        plot.SetPixel(px, py,
                      ColorMapRange(o.cell_overlay->values[k], o.cell_overlay->min,
                                    o.cell_overlay->max, o.cell_overlay->kind));
      } else if (cells[k].count > 0) {
        const double z = *map.elevation(c);
        plot.SetPixel(px, py,
                      ColorMapRange(z, L.elevation.min, L.elevation.max, o.elevation_colors));
      }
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
  for (std::size_t k = 0; k < o.default_foothold_labels.size(); ++k) {
    DrawLabel(plot, ToLocal(local, o.default_footholds_W[k]), 8.0, o.default_foothold_labels[k],
              style);
  }
  for (const MapPointOverlay& p : o.points) {
    DrawLabel(plot, ToLocal(local, p.p_W), p.radius_px, p.text, style);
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
