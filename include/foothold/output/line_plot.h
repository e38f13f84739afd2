#pragma once
/// @file
/// Line plots of several series, for learning curves and the walking experiment's body angles
/// (paper Fig. 14) and foot heights (Fig. 15).

#include <optional>
#include <string>
#include <vector>

#include "foothold/output/plot_axes.h"

namespace foothold {

/// One curve. Points with a non-finite x or y are skipped and break the line there.
struct LineSeries {
  std::string name{};       ///< Legend text; empty = not in the legend.
  std::vector<double> x{};  ///< Abscissae (same size as y).
  std::vector<double> y{};  ///< Ordinates.
  Rgb color{colors::kBlue};
  double thickness_px{2.0};
  bool dashed{false};
  std::optional<MarkerShape> marker{};  ///< A marker at every point, e.g. for few points.
};

/// A vertical dashed line at x, e.g. a phase boundary t1 .. t4 of Fig. 15.
struct VerticalMarker {
  double x{0.0};
  std::string label{};  ///< Drawn above the plot area, centred on the line.
  Rgb color{colors::kGreen};
};

/// A shaded horizontal band y_min <= y <= y_max, e.g. the +-2 degree band of Fig. 14.
struct HorizontalBand {
  double y_min{0.0};
  double y_max{0.0};
  std::string label{};       ///< Legend text.
  Rgb color{200, 225, 245};  ///< Fill colour (a light tint).
};

/// A line plot: series, axis labels, title, legend (outside the plot, on the right), optional
/// vertical markers and horizontal bands.
class LinePlot {
 public:
  /// An empty plot.
  LinePlot(std::string title, std::string x_label, std::string y_label);

  /// Adds a curve. Throws InputError naming the series when x and y differ in size.
  void AddSeries(LineSeries series);
  /// Adds a vertical dashed line.
  void AddVerticalMarker(VerticalMarker marker);
  /// Adds a band. Throws InputError when y_max < y_min or either is not finite.
  void AddHorizontalBand(HorizontalBand band);
  /// Fixes the x range (default: the data's, with the markers); throws InputError unless
  /// min < max.
  void SetXRange(AxisRange range);
  /// Fixes the y range (default: the data's and the bands', padded by 5 %).
  void SetYRange(AxisRange range);
  /// Text under the x-axis label, left-aligned, one or more lines ('\n'), e.g. what the
  /// vertical markers mean; the plot area shrinks to make room.
  void set_caption(std::string caption) { caption_ = std::move(caption); }
  /// Light grid lines at the ticks (default on).
  void set_grid(bool grid) { grid_ = grid; }
  /// Fonts and colours.
  FigureStyle& mutable_style() { return style_; }

  /// Draws the plot into a width x height image [px]. Throws InputError when there is nothing
  /// finite to plot and no range was set, or the size leaves no room for the plot area.
  Figure Render(int width_px = 960, int height_px = 560) const;

 private:
  /// Draws the plot area of `t`: the bands, the grid (with `axes`' labels), the vertical
  /// markers' lines and the series, clipped to it.
  void DrawPlotArea(Canvas& canvas, const PlotTransform& t, const AxesOptions& axes) const;

  std::string title_, x_label_, y_label_, caption_;
  std::vector<LineSeries> series_;
  std::vector<VerticalMarker> markers_;
  std::vector<HorizontalBand> bands_;
  std::optional<AxisRange> x_range_, y_range_;
  bool grid_{true};
  FigureStyle style_;
};

}  // namespace foothold
