#include "foothold/output/plot_axes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "foothold/base/error.h"
#include "foothold/base/format.h"

namespace foothold {

PlotTransform::PlotTransform(const PixelRect& area, const AxisRange& x, const AxisRange& y)
    : area_(area), x_(x), y_(y) {
  FOOTHOLD_CHECK(!area.empty(), "empty plot area " << area.width << " x " << area.height);
  FOOTHOLD_CHECK(std::isfinite(x.min) && std::isfinite(x.max) && x.max > x.min,
                 "x range [" << x.min << ", " << x.max << "]");
  FOOTHOLD_CHECK(std::isfinite(y.min) && std::isfinite(y.max) && y.max > y.min,
                 "y range [" << y.min << ", " << y.max << "]");
  sx_ = area.width / x.span();
  sy_ = area.height / y.span();
}

PixelPoint PlotTransform::ToPixel(double x, double y) const {
  return {area_.x - 0.5 + (x - x_.min) * sx_, area_.y + area_.height - 0.5 - (y - y_.min) * sy_};
}

double PlotTransform::XAt(double px) const {
  return x_.min + (px - (area_.x - 0.5)) / sx_;
}

double PlotTransform::YAt(double py) const {
  return y_.min + (area_.y + area_.height - 0.5 - py) / sy_;
}

std::vector<double> NiceTicks(double min, double max, int max_ticks) {
  FOOTHOLD_CHECK(std::isfinite(min) && std::isfinite(max) && max > min,
                 "tick range [" << min << ", " << max << "]");
  max_ticks = std::max(max_ticks, 2);
  const double span = max - min;
  const double raw = span / max_ticks;
  double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  constexpr std::array<double, 3> kMantissas{1.0, 2.0, 5.0};
  std::vector<double> ticks;
  for (int round = 0; round < 8; ++round, magnitude *= 10.0) {
    for (double m : kMantissas) {
      const double step = m * magnitude;
      const double first = std::ceil(min / step - 1e-9);
      const double last = std::floor(max / step + 1e-9);
      const double ticks_here = last - first + 1.0;  // as a double: a huge span overflows int
      if (ticks_here <= max_ticks) {
        const int count = static_cast<int>(ticks_here);
        ticks.clear();
        for (int k = 0; k < count; ++k) {
          double v = (first + k) * step;
          if (std::abs(v) < step * 1e-9) v = 0.0;
          ticks.push_back(v);
        }
        return ticks;
      }
    }
  }
  return {min, max};
}

std::string FormatTick(double value, double step) {
  int decimals = 0;
  if (step > 0.0 && std::isfinite(step)) {
    decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  }
  decimals = std::min(decimals, 9);
  std::string s = FormatFixed(value, decimals);
  // "-0", "-0.00": a rounded zero has no sign.
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

namespace {

int Px(double v) {
  return static_cast<int>(std::ceil(v));
}

double StepOf(const std::vector<double>& ticks) {
  return ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
}

std::vector<std::string> Labels(const std::vector<double>& ticks) {
  std::vector<std::string> labels;
  const double step = StepOf(ticks);
  for (double t : ticks) labels.push_back(FormatTick(t, step));
  return labels;
}

std::vector<double> ChooseYTicks(const AxisRange& y, int height_px, const AxesOptions& options,
                                 const FigureStyle& style) {
  if (!options.y_ticks.empty()) return options.y_ticks;
  const int label_height = TextHeight("0", style.tick_size);
  return NiceTicks(y.min, y.max, std::max(2, height_px / (label_height * 3)));
}

std::vector<double> ChooseXTicks(const PlotTransform& t, const AxesOptions& options,
                                 const FigureStyle& style) {
  if (!options.x_ticks.empty()) return options.x_ticks;
  const int gap = static_cast<int>(style.tick_size);
  // Fewer and fewer ticks until neighbouring labels keep `gap` between them.
  for (int max_ticks = std::max(2, t.area().width / 40); max_ticks >= 2; --max_ticks) {
    const std::vector<double> ticks = NiceTicks(t.x_range().min, t.x_range().max, max_ticks);
    const std::vector<std::string> labels = Labels(ticks);
    bool fits = true;
    for (std::size_t k = 1; k < ticks.size() && fits; ++k) {
      const double spacing = (ticks[k] - ticks[k - 1]) * t.x_scale();
      const double needed =
          (TextWidth(labels[k - 1], style.tick_size) + TextWidth(labels[k], style.tick_size)) /
              2.0 +
          gap;
      if (spacing < needed) fits = false;
    }
    if (fits) return ticks;
  }
  return NiceTicks(t.x_range().min, t.x_range().max, 2);
}

int YTickLabelWidth(const std::vector<double>& ticks, const FigureStyle& style) {
  int widest = 0;
  for (const std::string& l : Labels(ticks)) {
    widest = std::max(widest, TextWidth(l, style.tick_size));
  }
  return widest;
}

constexpr int kTickLabelGap = 6;  // Between a tick mark and its label [px].

}  // namespace

AxesMargins ComputeAxesMargins(const AxisRange& y_range, int plot_height_px,
                               const AxesOptions& options, const FigureStyle& style) {
  AxesMargins m;
  const std::vector<double> y_ticks = ChooseYTicks(y_range, plot_height_px, options, style);
  m.left = style.tick_length_px + kTickLabelGap + YTickLabelWidth(y_ticks, style);
  if (!options.y_label.empty()) {
    m.left += 12 + TextHeight(options.y_label, style.label_size) + Px(Descent(style.label_size));
  }
  const int tick_text = TextHeight("0", style.tick_size);
  m.bottom = style.tick_length_px + kTickLabelGap + tick_text + Px(Descent(style.tick_size));
  if (!options.x_label.empty()) {
    m.bottom += 10 + TextHeight(options.x_label, style.label_size) + Px(Descent(style.label_size));
  }
  return m;
}

void DrawAxes(Canvas& canvas, const PlotTransform& t, const AxesOptions& options,
              const FigureStyle& style) {
  const PixelRect& a = t.area();
  const std::vector<double> x_ticks = ChooseXTicks(t, options, style);
  const std::vector<double> y_ticks = ChooseYTicks(t.y_range(), a.height, options, style);
  FOOTHOLD_CHECK(options.x_tick_labels.empty() || options.x_tick_labels.size() == x_ticks.size(),
                 options.x_tick_labels.size()
                     << " x tick labels for " << x_ticks.size() << " ticks");
  const std::vector<std::string> x_labels =
      options.x_tick_labels.empty() ? Labels(x_ticks) : options.x_tick_labels;
  const std::vector<std::string> y_labels = Labels(y_ticks);
  auto column = [&](double x) { return static_cast<int>(std::lround(t.ToPixel(x, 0.0).x)); };
  auto row = [&](double y) { return static_cast<int>(std::lround(t.ToPixel(0.0, y).y)); };

  if (options.grid) {
    for (double x : x_ticks) {
      if (!options.vertical_grid_lines) break;
      const int c = column(x);
      if (c > a.x && c < a.right()) canvas.FillRect({c, a.y, 1, a.height}, style.grid_color);
    }
    for (double y : y_ticks) {
      const int r = row(y);
      if (r > a.y && r < a.bottom()) canvas.FillRect({a.x, r, a.width, 1}, style.grid_color);
    }
    return;
  }

  if (options.frame)
    canvas.DrawRect({a.x - 1, a.y - 1, a.width + 2, a.height + 2}, style.axis_color);
  const TextStyle x_tick_style{style.tick_size, TextAlign::kCenter, TextBaseline::kTop};
  for (std::size_t k = 0; k < x_ticks.size(); ++k) {
    const int c = column(x_ticks[k]);
    if (c < a.x - 1 || c > a.right() + 1) continue;
    canvas.FillRect({c, a.bottom() + 1, 1, style.tick_length_px}, style.axis_color);
    canvas.DrawText(c, a.bottom() + 1 + style.tick_length_px + kTickLabelGap, x_labels[k],
                    style.text_color, x_tick_style);
  }
  const TextStyle y_tick_style{style.tick_size, TextAlign::kRight, TextBaseline::kMiddle};
  for (std::size_t k = 0; k < y_ticks.size(); ++k) {
    const int r = row(y_ticks[k]);
    if (r < a.y - 1 || r > a.bottom() + 1) continue;
    canvas.FillRect({a.x - 1 - style.tick_length_px, r, style.tick_length_px, 1}, style.axis_color);
    canvas.DrawText(a.x - 1 - style.tick_length_px - kTickLabelGap, r, y_labels[k],
                    style.text_color, y_tick_style);
  }
  const int tick_text = TextHeight("0", style.tick_size);
  if (!options.x_label.empty()) {
    const int y = a.bottom() + 1 + style.tick_length_px + kTickLabelGap + tick_text +
                  Px(Descent(style.tick_size)) + 10;
    canvas.DrawText(a.x + a.width / 2, y, options.x_label, style.text_color,
                    {style.label_size, TextAlign::kCenter, TextBaseline::kTop});
  }
  if (!options.y_label.empty()) {
    const AxesMargins m = ComputeAxesMargins(t.y_range(), a.height, options, style);
    canvas.DrawText(a.x - 1 - m.left, a.y + a.height / 2, options.y_label, style.text_color,
                    {style.label_size, TextAlign::kCenter, TextBaseline::kTop, true});
  }
}

void DrawTitle(Canvas& canvas, const PixelRect& plot_area, const std::string& title,
               const FigureStyle& style, int gap_px) {
  if (title.empty()) return;
  // Centred over the plot area, but moved right or left as far as needed to stay in the image
  // (a title wider than the plot area would otherwise be cut at the left edge).
  const int width = TextWidth(title, style.title_size);
  const int margin = 4;
  int center = plot_area.x + plot_area.width / 2;
  center = std::max(center, margin + width / 2);
  center =
      std::min(center, std::max(margin + width / 2, canvas.width() - margin - (width + 1) / 2));
  canvas.DrawText(center, plot_area.y - gap_px, title, style.text_color,
                  {style.title_size, TextAlign::kCenter, TextBaseline::kBottom});
}

void DrawMarker(Canvas& canvas, PixelPoint c, MarkerShape shape, Rgb color, double r,
                double thickness) {
  const double outline = 1.5;
  switch (shape) {
    case MarkerShape::kDot:
      canvas.FillCircle(c, r, colors::kWhite);
      canvas.FillCircle(c, r - outline, color);
      break;
    case MarkerShape::kRing: canvas.DrawCircle(c, r - thickness / 2.0, color, thickness); break;
    case MarkerShape::kDiamond: {
      const std::array<PixelPoint, 4> outer{PixelPoint{c.x, c.y - r}, PixelPoint{c.x + r, c.y},
                                            PixelPoint{c.x, c.y + r}, PixelPoint{c.x - r, c.y}};
      const double q = r - outline * 1.4;
      const std::array<PixelPoint, 4> inner{PixelPoint{c.x, c.y - q}, PixelPoint{c.x + q, c.y},
                                            PixelPoint{c.x, c.y + q}, PixelPoint{c.x - q, c.y}};
      canvas.FillPolygon(outer, colors::kWhite);
      canvas.FillPolygon(inner, color);
      break;
    }
    case MarkerShape::kHollowDiamond: {
      const double q = r - thickness / 2.0;
      const std::array<PixelPoint, 4> path{PixelPoint{c.x, c.y - q}, PixelPoint{c.x + q, c.y},
                                           PixelPoint{c.x, c.y + q}, PixelPoint{c.x - q, c.y}};
      canvas.DrawPolygon(path, colors::kWhite, thickness + 2.0 * outline);
      canvas.DrawPolygon(path, color, thickness);
      break;
    }
    case MarkerShape::kSquare: {
      const double s = r * 0.85;
      const std::array<PixelPoint, 4> outer{
          PixelPoint{c.x - s, c.y - s}, PixelPoint{c.x + s, c.y - s}, PixelPoint{c.x + s, c.y + s},
          PixelPoint{c.x - s, c.y + s}};
      const double q = s - outline;
      const std::array<PixelPoint, 4> inner{
          PixelPoint{c.x - q, c.y - q}, PixelPoint{c.x + q, c.y - q}, PixelPoint{c.x + q, c.y + q},
          PixelPoint{c.x - q, c.y + q}};
      canvas.FillPolygon(outer, colors::kWhite);
      canvas.FillPolygon(inner, color);
      break;
    }
    case MarkerShape::kCross: {
      const double d = r * 0.75;
      canvas.DrawLine({c.x - d, c.y - d}, {c.x + d, c.y + d}, color, thickness);
      canvas.DrawLine({c.x - d, c.y + d}, {c.x + d, c.y - d}, color, thickness);
      break;
    }
    case MarkerShape::kTriangle: {
      const std::array<PixelPoint, 3> outer{PixelPoint{c.x, c.y - r},
                                            PixelPoint{c.x + r * 0.87, c.y + r * 0.5},
                                            PixelPoint{c.x - r * 0.87, c.y + r * 0.5}};
      const double q = r - outline * 2.0;
      const std::array<PixelPoint, 3> inner{PixelPoint{c.x, c.y - q},
                                            PixelPoint{c.x + q * 0.87, c.y + q * 0.5},
                                            PixelPoint{c.x - q * 0.87, c.y + q * 0.5}};
      canvas.FillPolygon(outer, colors::kWhite);
      canvas.FillPolygon(inner, color);
      break;
    }
  }
}

namespace {

constexpr int kLegendPad = 8;           // Inside the frame [px].
constexpr int kLegendSymbolWidth = 30;  // [px].
constexpr int kLegendSymbolGap = 8;     // Between symbol and text [px].
constexpr int kLegendEntryGap = 22;     // Between entries of a one-row legend [px].

int LegendRowHeight(const FigureStyle& style) {
  return std::max(18, TextHeight("0", style.label_size) + Px(Descent(style.label_size)) + 8);
}

int EntryWidth(const LegendEntry& e, const FigureStyle& style) {
  return kLegendSymbolWidth + kLegendSymbolGap + TextWidth(e.name, style.label_size);
}

}  // namespace

void DrawLegendSymbol(Canvas& canvas, PixelPoint c, const LegendEntry& e, int size_px) {
  const double half = size_px / 2.0;
  switch (e.symbol) {
    case LegendEntry::Symbol::kLine:
      canvas.DrawLine({c.x - half, c.y}, {c.x + half, c.y}, e.color, 3.0);
      break;
    case LegendEntry::Symbol::kDashedLine:
      canvas.DrawLine({c.x - half, c.y}, {c.x + half, c.y}, e.color, 2.0, Dash{6.0, 4.0});
      break;
    case LegendEntry::Symbol::kBox:
    case LegendEntry::Symbol::kFilledBox: {
      const int h = std::min(size_px * 2 / 3, 16);
      const PixelRect box{static_cast<int>(std::lround(c.x - half)),
                          static_cast<int>(std::lround(c.y - h / 2.0)), size_px, h};
      if (e.symbol == LegendEntry::Symbol::kFilledBox) {
        canvas.FillRect(box, e.color);
        if (e.hatch) {
          const PixelBox area{box.x - 0.5, box.y - 0.5, box.x + box.width - 0.5,
                              box.y + box.height - 0.5};
          canvas.Hatch(std::span(&area, 1), *e.hatch);
        }
        canvas.DrawRect(box, colors::kDarkGray);
      } else {
        canvas.DrawRect(box, e.color, 2);
      }
      break;
    }
    case LegendEntry::Symbol::kArrow:
      canvas.DrawArrow({c.x - half, c.y}, {c.x + half, c.y}, e.color, 3.0, 11.0);
      break;
    case LegendEntry::Symbol::kMarker:
      DrawMarker(canvas, c, e.marker, e.color, std::min(half, 8.0));
      break;
  }
}

namespace {

std::vector<int> ColumnWidths(const std::vector<LegendEntry>& entries, int columns,
                              const FigureStyle& style) {
  std::vector<int> widths(static_cast<std::size_t>(columns), 0);
  for (std::size_t k = 0; k < entries.size(); ++k) {
    int& w = widths[k % static_cast<std::size_t>(columns)];
    w = std::max(w, EntryWidth(entries[k], style));
  }
  return widths;
}

int ClampColumns(const std::vector<LegendEntry>& entries, int columns) {
  return std::clamp(columns, 1, std::max(1, static_cast<int>(entries.size())));
}

}  // namespace

std::pair<int, int> LegendSize(const std::vector<LegendEntry>& entries, int columns,
                               const FigureStyle& style) {
  if (entries.empty()) return {0, 0};
  columns = ClampColumns(entries, columns);
  const std::vector<int> widths = ColumnWidths(entries, columns, style);
  int total = 0;
  for (int w : widths) total += w;
  total += kLegendEntryGap * (columns - 1);
  const int rows = (static_cast<int>(entries.size()) + columns - 1) / columns;
  return {2 * kLegendPad + total, 2 * kLegendPad + LegendRowHeight(style) * rows};
}

int LegendColumnsToFit(const std::vector<LegendEntry>& entries, int max_width_px,
                       const FigureStyle& style) {
  for (int columns = static_cast<int>(entries.size()); columns > 1; --columns) {
    if (LegendSize(entries, columns, style).first <= max_width_px) return columns;
  }
  return 1;
}

void DrawLegend(Canvas& canvas, int x, int y, const std::vector<LegendEntry>& entries, int columns,
                const FigureStyle& style) {
  if (entries.empty()) return;
  columns = ClampColumns(entries, columns);
  const auto [w, h] = LegendSize(entries, columns, style);
  canvas.FillRect({x, y, w, h}, style.background);
  canvas.DrawRect({x, y, w, h}, Blend(style.axis_color, style.background, 0.6));
  const std::vector<int> widths = ColumnWidths(entries, columns, style);
  const int row = LegendRowHeight(style);
  const int cap = TextHeight("0", style.label_size);
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const LegendEntry& e = entries[k];
    const int col = static_cast<int>(k % static_cast<std::size_t>(columns));
    const int r = static_cast<int>(k / static_cast<std::size_t>(columns));
    int cx = x + kLegendPad;
    for (int c = 0; c < col; ++c) cx += widths[static_cast<std::size_t>(c)] + kLegendEntryGap;
    const int cy = y + kLegendPad + r * row;
    const int mid = cy + row / 2 - Px(Descent(style.label_size)) / 2;
    DrawLegendSymbol(canvas, {cx + kLegendSymbolWidth / 2.0, static_cast<double>(mid)}, e,
                     kLegendSymbolWidth - 4);
    canvas.DrawText(cx + kLegendSymbolWidth + kLegendSymbolGap, mid - cap / 2, e.name,
                    style.text_color, {style.label_size, TextAlign::kLeft, TextBaseline::kTop});
  }
}

}  // namespace foothold
