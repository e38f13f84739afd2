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

double Total(const StackedBar& bar) {
  double total = 0.0;
  for (double s : bar.segments) total += s;
  return total;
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

Image BarChart::Render(int width_px, int height_px) const {
  if (groups_.empty()) throw InputError("bar chart '" + title_ + "' has no groups to draw.");
  const FigureStyle& style = style_;

  bool any_interval = false, any_reference = false;
  double y_hi = 0.0;
  for (const BarGroup& g : groups_) {
    for (const StackedBar& b : g.bars) {
      y_hi = std::max(y_hi, Total(b));
      if (b.interval) {
        any_interval = true;
        y_hi = std::max(y_hi, b.interval->max);
      }
    }
    if (g.reference) {
      any_reference = true;
      y_hi = std::max(y_hi, *g.reference);
    }
  }
  AxisRange y_range = y_range_ ? *y_range_ : AxisRange{0.0, y_hi > 0.0 ? y_hi * 1.1 : 1.0};

  std::vector<LegendEntry> legend;
  // Top component first, as it is stacked on top.
  for (std::size_t k = stack_names_.size(); k-- > 0;) {
    legend.push_back({stack_names_[k], stack_colors_[k], LegendEntry::Symbol::kFilledBox});
  }
  if (any_interval) legend.push_back({"95% interval", colors::kBlack, LegendEntry::Symbol::kLine});
  if (any_reference) {
    legend.push_back(
        {reference_label_, kReferenceColor, LegendEntry::Symbol::kMarker, MarkerShape::kDiamond});
  }

  AxesOptions axes;
  axes.y_label = y_label_;
  axes.grid = false;
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    axes.x_ticks.push_back(static_cast<double>(g));
    axes.x_tick_labels.push_back(groups_[g].name);
  }
  const int title_h =
      title_.empty() ? 0 : Image::TextHeight(title_, style.title_scale) + 4 * style.title_scale;
  const auto [legend_w, legend_h] = LegendSize(legend, 1, style);
  const int top = kPad + title_h + 10;
  const int bottom_margin = ComputeAxesMargins(y_range, 100, axes, style).bottom;
  const int plot_h = height_px - top - bottom_margin - kPad;
  const int left = plot_h > 0 ? kPad + ComputeAxesMargins(y_range, plot_h, axes, style).left : 0;
  const int plot_w = width_px - left - kPad - legend_w - kLegendGap;
  if (plot_h < 40 || plot_w < 40 || legend_h > height_px) {
    std::ostringstream msg;
    msg << "bar chart '" << title_ << "': an image of " << width_px << " x " << height_px
        << " px leaves no room for the plot area.";
    throw InputError(msg.str());
  }
  const PixelRect area{left, top, plot_w, plot_h};
  const AxisRange x_range{-0.5, static_cast<double>(groups_.size()) - 0.5};
  const PlotTransform local({0, 0, plot_w, plot_h}, x_range, y_range);

  Image plot(plot_w, plot_h, style.background);
  {
    AxesOptions grid;
    grid.grid = true;
    grid.vertical_grid_lines = false;
    DrawAxes(plot, local, grid, style);
  }
  const TextStyle bar_label_style{style.tick_scale, TextAlign::kCenter, TextBaseline::kBottom};
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    const BarGroup& group = groups_[g];
    const double slot = kGroupWidth / static_cast<double>(group.bars.size());
    const double group_left = static_cast<double>(g) - kGroupWidth / 2.0;
    for (std::size_t b = 0; b < group.bars.size(); ++b) {
      const StackedBar& bar = group.bars[b];
      const double center = group_left + slot * (static_cast<double>(b) + 0.5);
      const double half = slot * kBarFill / 2.0;
      const int c0 = static_cast<int>(std::lround(local.ToPixel(center - half, 0.0).x));
      const int c1 = static_cast<int>(std::lround(local.ToPixel(center + half, 0.0).x));
      double base = std::max(y_range.min, 0.0);
      for (std::size_t s = 0; s < bar.segments.size(); ++s) {
        const double top_value = base + bar.segments[s];
        const int r0 = static_cast<int>(std::lround(local.ToPixel(0.0, top_value).y));
        const int r1 = static_cast<int>(std::lround(local.ToPixel(0.0, base).y));
        if (r1 > r0) plot.FillRect({c0, r0, c1 - c0 + 1, r1 - r0}, stack_colors_[s]);
        base = top_value;
      }
      const int r_top = static_cast<int>(std::lround(local.ToPixel(0.0, base).y));
      const int r_base = static_cast<int>(std::lround(local.ToPixel(0.0, 0.0).y));
      if (r_base > r_top) {
        plot.DrawRect({c0, r_top, c1 - c0 + 1, r_base - r_top + 1}, colors::kDarkGray);
      }
      double label_value = base;
      const double cx = local.ToPixel(center, 0.0).x;
      if (bar.interval) {
        const double lo = local.ToPixel(0.0, bar.interval->min).y;
        const double hi = local.ToPixel(0.0, bar.interval->max).y;
        const double cap = std::max(4.0, (c1 - c0) * 0.2);
        plot.DrawLine({cx, lo}, {cx, hi}, colors::kBlack, 2.0);
        plot.DrawLine({cx - cap, lo}, {cx + cap, lo}, colors::kBlack, 2.0);
        plot.DrawLine({cx - cap, hi}, {cx + cap, hi}, colors::kBlack, 2.0);
        label_value = std::max(label_value, bar.interval->max);
      }
      if (!bar.label.empty()) {
        const int y = static_cast<int>(std::lround(local.ToPixel(0.0, label_value).y)) - 6;
        plot.DrawText(static_cast<int>(std::lround(cx)), y, bar.label, style.text_color,
                      bar_label_style);
      }
    }
    if (group.reference) {
      const double y = local.ToPixel(0.0, *group.reference).y;
      const double x0 = local.ToPixel(group_left, 0.0).x;
      const double x1 = local.ToPixel(group_left + kGroupWidth, 0.0).x;
      plot.DrawDashedLine({x0, y}, {x1, y}, kReferenceColor, 2.0, 6.0, 4.0);
      DrawMarker(plot, {x1 + 4.0, y}, MarkerShape::kDiamond, kReferenceColor, 8.0);
    }
  }

  Image figure(width_px, height_px, style.background);
  for (int py = 0; py < plot_h; ++py) {
    for (int px = 0; px < plot_w; ++px) figure.SetPixel(left + px, top + py, plot.pixel(px, py));
  }
  DrawAxes(figure, PlotTransform(area, x_range, y_range), axes, style);
  DrawTitle(figure, area, title_, style, 10);
  DrawLegend(figure, area.x + area.width + kLegendGap, area.y, legend, 1, style);
  return figure;
}

}  // namespace foothold
