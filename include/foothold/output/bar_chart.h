#pragma once
/// @file
/// Grouped, stacked bar charts with 95 % intervals and a reference value per group, e.g. the
/// walking failure rate per foothold strategy split by cause (paper Fig. 16).

#include <optional>
#include <string>
#include <vector>

#include "foothold/output/plot_axes.h"

namespace foothold {

/// One bar: a stack of segments, bottom to top, one per BarChart stack component. A bar whose
/// total is 0 is drawn as a dark line on the zero line, so that "none" is seen, not missed.
struct StackedBar {
  /// Drawn above the bar and its interval, e.g. the rate and its count "0 % (0 of 10)".
  std::string label{};
  std::vector<double> segments{};  ///< Heights of the stack components (>= 0).
  /// Interval of the bar's total, e.g. the 95 % Wilson interval of a failure rate: an error bar.
  std::optional<AxisRange> interval{};
};

/// A group of bars sharing a name on the x axis, e.g. one strategy.
struct BarGroup {
  std::string name{};              ///< Under the group.
  std::vector<StackedBar> bars{};  ///< At least one.
  /// A reference value for the group, e.g. the paper's failure rate: a black diamond marker
  /// with a short horizontal line across the group.
  std::optional<double> reference{};
};

/// The chart.
class BarChart {
 public:
  /// `stack_names` and `stack_colors` name and colour the components of every bar's stack
  /// (same size, at least one); throws InputError otherwise.
  BarChart(std::string title, std::string y_label, std::vector<std::string> stack_names,
           std::vector<Rgb> stack_colors);

  /// Adds a group. Throws InputError naming the group when it has no bars, a bar's segment
  /// count differs from the stack component count, a segment is negative or not finite, or an
  /// interval is reversed.
  void AddGroup(BarGroup group);
  /// Legend text of the reference markers (default "reference").
  void set_reference_label(std::string label) { reference_label_ = std::move(label); }
  /// Fixes the y range (default 0 .. the largest total, interval or reference, plus 10 %).
  void SetYRange(AxisRange range);
  /// Fonts and colours.
  FigureStyle& mutable_style() { return style_; }

  /// Draws the chart into a width x height image [px]. Throws InputError when there are no
  /// groups or the size leaves no room for the plot area.
  Figure Render(int width_px = 900, int height_px = 560) const;

 private:
  /// Draws the plot area of `t`: the grid, the bars from max(y_min, 0) up [data units] and the
  /// groups' references.
  void DrawPlotArea(Canvas& canvas, const PlotTransform& t, double y_min) const;

  std::string title_, y_label_;
  std::vector<std::string> stack_names_;
  std::vector<Rgb> stack_colors_;
  std::vector<BarGroup> groups_;
  std::string reference_label_{"reference"};
  std::optional<AxisRange> y_range_;
  FigureStyle style_;
};

}  // namespace foothold
