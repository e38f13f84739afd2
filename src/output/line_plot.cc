#include "foothold/output/line_plot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "foothold/base/error.h"

namespace foothold {

namespace {

constexpr int kPad = 16;        // Outer margin [px].
constexpr int kLegendGap = 20;  // Between the plot area and the legend [px].

/// Extends [lo, hi] by v when v is finite.
void Extend(double v, double& lo, double& hi) {
  if (!std::isfinite(v)) return;
  lo = std::min(lo, v);
  hi = std::max(hi, v);
}

/// A non-empty range around [lo, hi]: a single value gets +-5 % of its size (or +-0.5).
AxisRange Widen(double lo, double hi) {
  if (hi > lo) return {lo, hi};
  const double half = std::abs(lo) > 0.0 ? std::abs(lo) * 0.05 : 0.5;
  return {lo - half, lo + half};
}

/// A non-empty range around [lo, hi] (Widen) padded by 5 % of its span on either side.
AxisRange PaddedRange(double lo, double hi) {
  AxisRange range = Widen(lo, hi);
  const double pad = 0.05 * range.span();
  return {range.min - pad, range.max + pad};
}

/// The extent of the finite data [data units]: the series' points with both coordinates finite,
/// the markers in x and the bands in y; lo = +inf and hi = -inf on an axis without any.
struct DataExtent {
  double x_lo, x_hi, y_lo, y_hi;
};
DataExtent ExtentOf(const std::vector<LineSeries>& series,
                    const std::vector<VerticalMarker>& markers,
                    const std::vector<HorizontalBand>& bands) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double x_lo = kInf, x_hi = -kInf, y_lo = kInf, y_hi = -kInf;
  for (const LineSeries& s : series) {
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
      Extend(s.x[k], x_lo, x_hi);
      Extend(s.y[k], y_lo, y_hi);
    }
  }
  for (const VerticalMarker& m : markers) Extend(m.x, x_lo, x_hi);
  for (const HorizontalBand& b : bands) {
    Extend(b.y_min, y_lo, y_hi);
    Extend(b.y_max, y_lo, y_hi);
  }
  return {x_lo, x_hi, y_lo, y_hi};
}

/// The legend's entries: the named series (a marker for a single point), then the named bands.
std::vector<LegendEntry> LegendEntries(const std::vector<LineSeries>& series,
                                       const std::vector<HorizontalBand>& bands) {
  std::vector<LegendEntry> legend;
  for (const LineSeries& s : series) {
    if (s.name.empty()) continue;
    if (s.marker && s.x.size() <= 1) {
      legend.push_back({s.name, s.color, LegendEntry::Symbol::kMarker, *s.marker});
    } else {
      legend.push_back({s.name, s.color,
                        s.dashed ? LegendEntry::Symbol::kDashedLine : LegendEntry::Symbol::kLine});
    }
  }
  for (const HorizontalBand& b : bands) {
    if (!b.label.empty()) legend.push_back({b.label, b.color, LegendEntry::Symbol::kFilledBox});
  }
  return legend;
}

/// The height of one row of vertical-marker labels [px].
int MarkerRowHeight(const FigureStyle& style) {
  return TextHeight("0", style.tick_size) + 6;
}

/// A vertical marker's label and the row above the plot area it sits in (0 lowest).
struct MarkerLabel {
  const VerticalMarker* marker;
  int row;
};
struct MarkerLabels {
  std::vector<MarkerLabel> placed;
  int rows{0};
};

/// The rows of the markers' labels over a plot area from left_px, width_px wide [px]: centred on
/// their line, a label that would touch its left neighbour moves up a row.
MarkerLabels PlaceMarkerLabels(const std::vector<VerticalMarker>& markers, const AxisRange& x_range,
                               int left_px, int width_px, const FigureStyle& style) {
  std::vector<MarkerLabel> placed;
  std::vector<std::pair<double, const VerticalMarker*>> sorted;
  const PlotTransform tx({left_px, 0, width_px, 1}, x_range, {0.0, 1.0});
  for (const VerticalMarker& m : markers) {
    if (!m.label.empty()) sorted.push_back({tx.ToPixel(m.x, 0.0).x, &m});
  }
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<double> row_right;  // Right edge of the last label in each row [px].
  for (const auto& [c, m] : sorted) {
    const double half = TextWidth(m->label, style.tick_size) / 2.0;
    std::size_t row = 0;
    while (row < row_right.size() && c - half < row_right[row] + 8) ++row;
    if (row == row_right.size()) row_right.push_back(0.0);
    row_right[row] = c + half;
    placed.push_back({m, static_cast<int>(row)});
  }
  return {placed, static_cast<int>(row_right.size())};
}

/// What the layout of a line plot depends on [px], and its ranges [data units].
struct LayoutInputs {
  int width_px, height_px;  // the figure
  int title_h;              // the title's height, 0 without one
  int legend_room_px;       // the legend's width and its gap, 0 without a legend
  AxisRange x_range, y_range;
};

/// Where the plot area lies in the figure [px], and the rows of marker labels above it.
struct PlotLayout {
  int top{0}, plot_h{0}, left{0}, plot_w{0};
  int marker_rows{0};
};

/// The plot area left by the title, the axes' margins, the legend and the rows of marker labels
/// (which depend on the area's width: settled in at most two passes) [px].
PlotLayout LayOutPlot(const LayoutInputs& in, const std::vector<VerticalMarker>& markers,
                      const AxesOptions& axes, const FigureStyle& style) {
  const int marker_row_h = MarkerRowHeight(style);
  const int bottom_margin = ComputeAxesMargins(in.y_range, 100, axes, style).bottom;
  PlotLayout l;
  for (int pass = 0; pass < 2; ++pass) {
    l.top = kPad + in.title_h + 10 + l.marker_rows * marker_row_h;
    l.plot_h = in.height_px - l.top - bottom_margin - kPad;
    l.left = l.plot_h > 0 ? kPad + ComputeAxesMargins(in.y_range, l.plot_h, axes, style).left : 0;
    l.plot_w = in.width_px - l.left - kPad - in.legend_room_px;
    if (l.plot_w <= 0) break;
    const int rows = PlaceMarkerLabels(markers, in.x_range, l.left, l.plot_w, style).rows;
    if (rows == l.marker_rows) break;
    l.marker_rows = rows;
  }
  if (l.plot_w > 0 && l.marker_rows > 0) {
    l.top = kPad + in.title_h + 10 + l.marker_rows * marker_row_h;
    l.plot_h = in.height_px - l.top - bottom_margin - kPad;
  }
  return l;
}

/// Draws the series `s` with `t`: lines through its runs of finite points, and its markers.
void DrawSeries(Canvas& canvas, const PlotTransform& t, const LineSeries& s) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  std::vector<PixelPoint> points;
  for (std::size_t k = 0; k < s.x.size(); ++k) {
    const bool finite = std::isfinite(s.x[k]) && std::isfinite(s.y[k]);
    points.push_back(finite ? t.ToPixel(s.x[k], s.y[k]) : PixelPoint{kNan, kNan});
  }
  canvas.DrawPolyline(points, s.color, s.thickness_px,
                      s.dashed ? std::optional<Dash>(Dash{8.0, 5.0}) : std::nullopt);
  if (!s.marker) return;
  for (const PixelPoint& p : points) {
    if (std::isfinite(p.x)) DrawMarker(canvas, p, *s.marker, s.color, 2.0 * s.thickness_px + 2.0);
  }
}

/// Draws the placed marker labels in their rows above the plot area of `t`.
void DrawMarkerLabels(Canvas& figure, const PlotTransform& t, const MarkerLabels& labels,
                      const PlotLayout& layout, const FigureStyle& style) {
  const TextStyle marker_style{style.tick_size, TextAlign::kCenter, TextBaseline::kBottom};
  const int marker_row_h = MarkerRowHeight(style);
  for (const MarkerLabel& l : labels.placed) {
    const int c = static_cast<int>(std::lround(t.ToPixel(l.marker->x, 0.0).x));
    figure.DrawText(c, layout.top - 5 - l.row * marker_row_h, l.marker->label, l.marker->color,
                    marker_style);
  }
}

}  // namespace

LinePlot::LinePlot(std::string title, std::string x_label, std::string y_label)
    : title_(std::move(title)), x_label_(std::move(x_label)), y_label_(std::move(y_label)) {}

void LinePlot::AddSeries(LineSeries series) {
  if (series.x.size() != series.y.size()) {
    std::ostringstream msg;
    msg << "line plot series '" << series.name << "' has " << series.x.size() << " x values but "
        << series.y.size() << " y values.";
    throw InputError(msg.str());
  }
  series_.push_back(std::move(series));
}

void LinePlot::AddVerticalMarker(VerticalMarker marker) {
  markers_.push_back(std::move(marker));
}

void LinePlot::AddHorizontalBand(HorizontalBand band) {
  if (!std::isfinite(band.y_min) || !std::isfinite(band.y_max) || band.y_max < band.y_min) {
    std::ostringstream msg;
    msg << "line plot band '" << band.label << "' [" << band.y_min << ", " << band.y_max
        << "] is not a finite interval.";
    throw InputError(msg.str());
  }
  bands_.push_back(std::move(band));
}

void LinePlot::SetXRange(AxisRange range) {
  if (!(std::isfinite(range.min) && std::isfinite(range.max) && range.max > range.min)) {
    std::ostringstream msg;
    msg << "line plot x range [" << range.min << ", " << range.max << "] is empty.";
    throw InputError(msg.str());
  }
  x_range_ = range;
}

void LinePlot::SetYRange(AxisRange range) {
  if (!(std::isfinite(range.min) && std::isfinite(range.max) && range.max > range.min)) {
    std::ostringstream msg;
    msg << "line plot y range [" << range.min << ", " << range.max << "] is empty.";
    throw InputError(msg.str());
  }
  y_range_ = range;
}

Figure LinePlot::Render(int width_px, int height_px) const {
  const DataExtent extent = ExtentOf(series_, markers_, bands_);
  if ((!x_range_ && !(extent.x_hi >= extent.x_lo)) ||
      (!y_range_ && !(extent.y_hi >= extent.y_lo))) {
    throw InputError("line plot '" + title_ + "' has no finite point to plot and no range set.");
  }
  const AxisRange x_range = x_range_ ? *x_range_ : Widen(extent.x_lo, extent.x_hi);
  const AxisRange y_range = y_range_ ? *y_range_ : PaddedRange(extent.y_lo, extent.y_hi);
  const std::vector<LegendEntry> legend = LegendEntries(series_, bands_);
  const FigureStyle& style = style_;
  AxesOptions axes;
  axes.x_label = x_label_;
  axes.y_label = y_label_;
  const int title_h = title_.empty() ? 0 : TextHeight(title_, style.title_size) + 12;
  const auto [legend_w, legend_h] = LegendSize(legend, 1, style);
  const int caption_h = caption_.empty() ? 0
                                         : TextHeight(caption_, style.tick_size) +
                                               static_cast<int>(Descent(style.tick_size)) + 12;
  const PlotLayout layout =
      LayOutPlot({width_px, height_px - caption_h, title_h,
                  legend.empty() ? 0 : legend_w + kLegendGap, x_range, y_range},
                 markers_, axes, style);
  if (layout.plot_w < 40 || layout.plot_h < 40) {
    std::ostringstream msg;
    msg << "line plot '" << title_ << "': an image of " << width_px << " x " << height_px
        << " px leaves no room for the plot area.";
    throw InputError(msg.str());
  }
  const PixelRect area{layout.left, layout.top, layout.plot_w, layout.plot_h};
  const PlotTransform t(area, x_range, y_range);
  Canvas figure(width_px, height_px, style.background);
  figure.PushClip(area);
  DrawPlotArea(figure, t, axes);
  figure.PopClip();
  DrawAxes(figure, t, axes, style);
  DrawMarkerLabels(figure, t,
                   PlaceMarkerLabels(markers_, x_range, layout.left, layout.plot_w, style), layout,
                   style);
  DrawTitle(figure, area, title_, style, 10 + layout.marker_rows * MarkerRowHeight(style));
  if (!legend.empty())
    DrawLegend(figure, area.x + area.width + kLegendGap, area.y, legend, 1, style);
  if (!caption_.empty()) {
    figure.DrawText(kPad, height_px - kPad - caption_h + 12, caption_, style.text_color,
                    {style.tick_size, TextAlign::kLeft, TextBaseline::kTop});
  }
  return figure.Finish();
}

void LinePlot::DrawPlotArea(Canvas& canvas, const PlotTransform& t, const AxesOptions& axes) const {
  const PixelRect& a = t.area();
  for (const HorizontalBand& b : bands_) {
    const double top = t.ToPixel(0.0, b.y_max).y, bottom = t.ToPixel(0.0, b.y_min).y;
    canvas.FillBox({a.x - 0.5, top, a.x + a.width - 0.5, std::max(bottom, top + 1.0)}, b.color);
  }
  if (grid_) {
    AxesOptions grid = axes;
    grid.grid = true;
    DrawAxes(canvas, t, grid, style_);
  }
  for (const VerticalMarker& m : markers_) {
    const double c = t.ToPixel(m.x, 0.0).x;
    canvas.DrawLine({c, a.y - 0.5}, {c, a.y + a.height - 0.5}, m.color, 2.0, Dash{7.0, 5.0});
  }
  for (const LineSeries& s : series_) DrawSeries(canvas, t, s);
}

}  // namespace foothold
