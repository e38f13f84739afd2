#include "foothold/output/bar_chart.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "foothold/base/error.h"

namespace foothold {

namespace {

constexpr int kPad = 16;             // Outer margin [px].
constexpr int kLegendGap = 20;       // Between the plot area and the legend [px].
constexpr double kGroupWidth = 0.7;  // Part of a group's unit width its bars take.
constexpr double kBarFill = 0.8;     // Part of a bar slot the bar fills.
constexpr Rgb kReferenceColor = colors::kBlack;
constexpr int kZeroBarPx = 3;  // Height of a bar of 0 [px].

double Total(const StackedBar& bar) {
  double total = 0.0;
  for (double s : bar.segments) total += s;
  return total;
}

/// The highest total, interval or reference of the groups [data units] (0 at least), and
/// whether any bar has an interval and any group a reference.
struct GroupsExtent {
  bool any_interval{false}, any_reference{false};
  double y_hi{0.0};
};
GroupsExtent ExtentOf(const std::vector<BarGroup>& groups) {
  GroupsExtent e;
  for (const BarGroup& g : groups) {
    for (const StackedBar& b : g.bars) {
      e.y_hi = std::max(e.y_hi, Total(b));
      if (b.interval) {
        e.any_interval = true;
        e.y_hi = std::max(e.y_hi, b.interval->max);
      }
    }
    if (g.reference) {
      e.any_reference = true;
      e.y_hi = std::max(e.y_hi, *g.reference);
    }
  }
  return e;
}

/// The legend's entries: the stack components top first (as stacked), then the interval and
/// the reference marker when drawn.
std::vector<LegendEntry> LegendEntries(const std::vector<std::string>& stack_names,
                                       const std::vector<Rgb>& stack_colors,
                                       const GroupsExtent& extent,
                                       const std::string& reference_label) {
  std::vector<LegendEntry> legend;
  for (std::size_t k = stack_names.size(); k-- > 0;) {
    legend.push_back({stack_names[k], stack_colors[k], LegendEntry::Symbol::kFilledBox});
  }
  if (extent.any_interval) {
    legend.push_back({"95% interval", colors::kBlack, LegendEntry::Symbol::kLine});
  }
  if (extent.any_reference) {
    legend.push_back(
        {reference_label, kReferenceColor, LegendEntry::Symbol::kMarker, MarkerShape::kDiamond});
  }
  return legend;
}

/// The axes: the y label, no grid, and a tick named after each group at x = its index.
AxesOptions GroupAxes(const std::vector<BarGroup>& groups, const std::string& y_label) {
  AxesOptions axes;
  axes.y_label = y_label;
  axes.grid = false;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    axes.x_ticks.push_back(static_cast<double>(g));
    axes.x_tick_labels.push_back(groups[g].name);
  }
  return axes;
}

/// The plot area in the figure [px] left by the title, the axes' margins and the legend; throws
/// InputError naming the chart `title` when the image leaves too little.
PixelRect LayOutChart(const std::string& title, int width_px, int height_px,
                      const std::vector<LegendEntry>& legend, const AxisRange& y_range,
                      const AxesOptions& axes, const FigureStyle& style) {
  const int title_h = title.empty() ? 0 : TextHeight(title, style.title_size) + 12;
  const auto [legend_w, legend_h] = LegendSize(legend, 1, style);
  const int top = kPad + title_h + 10;
  const int bottom_margin = ComputeAxesMargins(y_range, 100, axes, style).bottom;
  const int plot_h = height_px - top - bottom_margin - kPad;
  const int left = plot_h > 0 ? kPad + ComputeAxesMargins(y_range, plot_h, axes, style).left : 0;
  const int plot_w = width_px - left - kPad - legend_w - kLegendGap;
  if (plot_h < 40 || plot_w < 40 || legend_h > height_px) {
    std::ostringstream msg;
    msg << "bar chart '" << title << "': an image of " << width_px << " x " << height_px
        << " px leaves no room for the plot area.";
    throw InputError(msg.str());
  }
  return {left, top, plot_w, plot_h};
}

/// Draws the bar's segments stacked from max(y_min, 0) in the columns c0..c1 [px], and its
/// outline; returns the top of the stack [data units].
double DrawStack(Canvas& plot, const PlotTransform& local, const StackedBar& bar, int c0, int c1,
                 double y_min, const std::vector<Rgb>& stack_colors) {
  double base = std::max(y_min, 0.0);
  for (std::size_t s = 0; s < bar.segments.size(); ++s) {
    const double top_value = base + bar.segments[s];
    const int r0 = static_cast<int>(std::lround(local.ToPixel(0.0, top_value).y));
    const int r1 = static_cast<int>(std::lround(local.ToPixel(0.0, base).y));
    if (r1 > r0) plot.FillRect({c0, r0, c1 - c0 + 1, r1 - r0}, stack_colors[s]);
    base = top_value;
  }
  const int r_top = static_cast<int>(std::lround(local.ToPixel(0.0, base).y));
  const int r_base = static_cast<int>(std::lround(local.ToPixel(0.0, std::max(y_min, 0.0)).y));
  // At least kZeroBarPx rows: a bar of 0 is a dark line on the zero line, not nothing.
  const int top = std::min(r_top, r_base - kZeroBarPx + 1);
  plot.DrawRect({c0, top, c1 - c0 + 1, r_base - top + 1}, colors::kDarkGray,
                r_base - r_top + 1 < kZeroBarPx ? kZeroBarPx : 1);
  return base;
}

/// Draws the error bar of `interval` at column cx [px], its caps scaled to the bar's width c0..c1.
void DrawInterval(Canvas& plot, const PlotTransform& local, const AxisRange& interval, double cx,
                  int c0, int c1) {
  const double lo = local.ToPixel(0.0, interval.min).y;
  const double hi = local.ToPixel(0.0, interval.max).y;
  const double cap = std::max(4.0, (c1 - c0) * 0.2);
  plot.DrawLine({cx, lo}, {cx, hi}, colors::kBlack, 2.0);
  plot.DrawLine({cx - cap, lo}, {cx + cap, lo}, colors::kBlack, 2.0);
  plot.DrawLine({cx - cap, hi}, {cx + cap, hi}, colors::kBlack, 2.0);
}

/// Draws one bar centred at x = center, slot wide [data units]: its stack, its interval and
/// its label above both.
void DrawBar(Canvas& plot, const PlotTransform& local, const StackedBar& bar, double center,
             double slot, double y_min, const std::vector<Rgb>& stack_colors,
             const FigureStyle& style) {
  const TextStyle bar_label_style{style.tick_size, TextAlign::kCenter, TextBaseline::kBottom};
  const double half = slot * kBarFill / 2.0;
  const int c0 = static_cast<int>(std::lround(local.ToPixel(center - half, 0.0).x));
  const int c1 = static_cast<int>(std::lround(local.ToPixel(center + half, 0.0).x));
  double label_value = DrawStack(plot, local, bar, c0, c1, y_min, stack_colors);
  const double cx = local.ToPixel(center, 0.0).x;
  if (bar.interval) {
    DrawInterval(plot, local, *bar.interval, cx, c0, c1);
    label_value = std::max(label_value, bar.interval->max);
  }
  if (!bar.label.empty()) {
    const int y = static_cast<int>(std::lround(local.ToPixel(0.0, label_value).y)) - 8;
    plot.DrawText(static_cast<int>(std::lround(cx)), y, bar.label, style.text_color,
                  bar_label_style);
  }
}

/// Draws a group's reference value as a dashed line over the group's width from x = group_left
/// [data units], ended by a diamond.
void DrawReference(Canvas& plot, const PlotTransform& local, double group_left, double reference) {
  const double y = local.ToPixel(0.0, reference).y;
  const double x0 = local.ToPixel(group_left, 0.0).x;
  const double x1 = local.ToPixel(group_left + kGroupWidth, 0.0).x;
  plot.DrawLine({x0, y}, {x1, y}, kReferenceColor, 2.0, Dash{6.0, 4.0});
  DrawMarker(plot, {x1 + 4.0, y}, MarkerShape::kDiamond, kReferenceColor, 8.0);
}

}  // namespace

BarChart::BarChart(std::string title, std::string y_label, std::vector<std::string> stack_names,
                   std::vector<Rgb> stack_colors)
    : title_(std::move(title)),
      y_label_(std::move(y_label)),
      stack_names_(std::move(stack_names)),
      stack_colors_(std::move(stack_colors)) {
  if (stack_names_.empty() || stack_names_.size() != stack_colors_.size()) {
    std::ostringstream msg;
    msg << "bar chart '" << title_ << "' needs one colour per stack component, got "
        << stack_names_.size() << " names and " << stack_colors_.size() << " colours.";
    throw InputError(msg.str());
  }
}

void BarChart::AddGroup(BarGroup group) {
  auto fail = [&](const std::string& what) {
    throw InputError("bar chart group '" + group.name + "': " + what + ".");
  };
  if (group.bars.empty()) fail("has no bars");
  for (const StackedBar& bar : group.bars) {
    if (bar.segments.size() != stack_names_.size()) {
      std::ostringstream msg;
      msg << "bar '" << bar.label << "' has " << bar.segments.size() << " segments, not "
          << stack_names_.size();
      fail(msg.str());
    }
    for (double s : bar.segments) {
      if (!std::isfinite(s) || s < 0.0) {
        std::ostringstream msg;
        msg << "bar '" << bar.label << "' has the segment height " << s;
        fail(msg.str());
      }
    }
    if (bar.interval && !(std::isfinite(bar.interval->min) && std::isfinite(bar.interval->max) &&
                          bar.interval->max >= bar.interval->min)) {
      std::ostringstream msg;
      msg << "bar '" << bar.label << "' has the interval [" << bar.interval->min << ", "
          << bar.interval->max << "]";
      fail(msg.str());
    }
  }
  if (group.reference && !std::isfinite(*group.reference)) fail("has a non-finite reference");
  groups_.push_back(std::move(group));
}

void BarChart::SetYRange(AxisRange range) {
  if (!(std::isfinite(range.min) && std::isfinite(range.max) && range.max > range.min)) {
    std::ostringstream msg;
    msg << "bar chart y range [" << range.min << ", " << range.max << "] is empty.";
    throw InputError(msg.str());
  }
  y_range_ = range;
}

Figure BarChart::Render(int width_px, int height_px) const {
  if (groups_.empty()) throw InputError("bar chart '" + title_ + "' has no groups to draw.");
  const FigureStyle& style = style_;
  const GroupsExtent extent = ExtentOf(groups_);
  const AxisRange y_range =
      y_range_ ? *y_range_ : AxisRange{0.0, extent.y_hi > 0.0 ? extent.y_hi * 1.1 : 1.0};
  const std::vector<LegendEntry> legend =
      LegendEntries(stack_names_, stack_colors_, extent, reference_label_);
  const AxesOptions axes = GroupAxes(groups_, y_label_);
  const PixelRect area = LayOutChart(title_, width_px, height_px, legend, y_range, axes, style);
  const AxisRange x_range{-0.5, static_cast<double>(groups_.size()) - 0.5};
  const PlotTransform t(area, x_range, y_range);
  Canvas figure(width_px, height_px, style.background);
  figure.PushClip(area);
  DrawPlotArea(figure, t, y_range.min);
  figure.PopClip();
  DrawAxes(figure, t, axes, style);
  DrawTitle(figure, area, title_, style, 10);
  DrawLegend(figure, area.x + area.width + kLegendGap, area.y, legend, 1, style);
  return figure.Finish();
}

void BarChart::DrawPlotArea(Canvas& canvas, const PlotTransform& t, double y_min) const {
  AxesOptions grid;
  grid.grid = true;
  grid.vertical_grid_lines = false;
  DrawAxes(canvas, t, grid, style_);
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    const BarGroup& group = groups_[g];
    const double slot = kGroupWidth / static_cast<double>(group.bars.size());
    const double group_left = static_cast<double>(g) - kGroupWidth / 2.0;
    for (std::size_t b = 0; b < group.bars.size(); ++b) {
      const double center = group_left + slot * (static_cast<double>(b) + 0.5);
      DrawBar(canvas, t, group.bars[b], center, slot, y_min, stack_colors_, style_);
    }
    if (group.reference) DrawReference(canvas, t, group_left, *group.reference);
  }
}

}  // namespace foothold
