#pragma once
/// @file
/// The 2D figure helper: a linear map from a world (data) rectangle to a pixel rectangle,
/// "nice" tick positions and the axes, ticks, grid, labels and title around a plot area.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "foothold/output/canvas.h"

namespace foothold {

/// A closed interval of data values [min, max] (in the axis' own unit, e.g. metres).
struct AxisRange {
  double min{0.0};  ///< Value at the left / bottom edge.
  double max{1.0};  ///< Value at the right / top edge; must exceed min.
  double span() const { return max - min; }
};

/// Maps data coordinates (x right, y up) onto a pixel rectangle (y down). The data rectangle's
/// edges coincide with the outer edges of the rectangle's border pixels.
class PlotTransform {
 public:
  PlotTransform() = default;
  /// Precondition: x and y spans are positive and finite, `area` is not empty (checked).
  PlotTransform(const PixelRect& area, const AxisRange& x, const AxisRange& y);

  const PixelRect& area() const { return area_; }
  const AxisRange& x_range() const { return x_; }
  const AxisRange& y_range() const { return y_; }

  /// Pixel position of data point (x, y) [continuous px].
  PixelPoint ToPixel(double x, double y) const;
  /// Data x of continuous pixel column px.
  double XAt(double px) const;
  /// Data y of continuous pixel row py.
  double YAt(double py) const;
  /// Pixels per data unit along x and y.
  double x_scale() const { return sx_; }
  double y_scale() const { return sy_; }

 private:
  PixelRect area_;
  AxisRange x_, y_;
  double sx_{1.0}, sy_{1.0};
};

/// Evenly spaced "nice" tick values (1, 2 or 5 times a power of ten apart) inside [min, max],
/// at most `max_ticks` of them (at least 2 when the interval allows). Precondition min < max.
std::vector<double> NiceTicks(double min, double max, int max_ticks);

/// Formats a tick value with the decimals its step needs (step 0.05 -> "0.15"), "-0" as "0";
/// every digit of any double (1e300 has 301), NaN as "nan".
std::string FormatTick(double value, double step);

/// Fonts and colours shared by all figures.
struct FigureStyle {
  double title_size{20.0};  ///< Font size of the figure title [px].
  double label_size{15.0};  ///< Font size of axis labels, legend and colour-bar titles [px].
  double tick_size{14.0};   ///< Font size of tick labels [px].
  Rgb background{colors::kWhite};
  Rgb axis_color{colors::kBlack};
  Rgb text_color{colors::kBlack};
  Rgb grid_color{colors::kGridGray};
  int tick_length_px{6};
};

/// What DrawAxes draws around a plot area.
struct AxesOptions {
  std::string x_label{};  ///< Under the x tick labels, e.g. "x [m]".
  std::string y_label{};  ///< Left of the y tick labels, vertical.
  /// Draw only light grid lines at the ticks (no frame, ticks or labels): call DrawAxes once
  /// with grid = true before the data and once with grid = false after it.
  bool grid{false};
  bool vertical_grid_lines{true};  ///< With grid: lines at the x ticks too, not only at y.
  bool frame{true};                ///< A box around the plot area.
  /// Tick values; empty = NiceTicks chosen so that the labels never overlap.
  std::vector<double> x_ticks{};
  std::vector<double> y_ticks{};
  /// Labels replacing the numbers at x_ticks (same size as x_ticks), e.g. category names.
  std::vector<std::string> x_tick_labels{};
};

/// Space DrawAxes needs outside the plot area [px]: left for the y ticks and label, bottom for
/// the x ticks and label.
struct AxesMargins {
  int left{0};
  int bottom{0};
};

/// Margins DrawAxes will use for the y tick labels of `y_range` and the labels in `options`.
AxesMargins ComputeAxesMargins(const AxisRange& y_range, int plot_height_px,
                               const AxesOptions& options, const FigureStyle& style = {});

/// Draws the frame, ticks, tick labels and axis labels of `transform`'s plot area, or only its
/// grid lines when options.grid is set.
void DrawAxes(Canvas& canvas, const PlotTransform& transform, const AxesOptions& options,
              const FigureStyle& style = {});

/// Draws `title` centred above the plot area, `gap_px` above its top edge (moved sideways as far
/// as needed to stay inside the canvas).
void DrawTitle(Canvas& canvas, const PixelRect& plot_area, const std::string& title,
               const FigureStyle& style = {}, int gap_px = 12);

/// Shape of a point marker.
/// Shape of a point marker. kHollowDiamond is a diamond outline with a white edge: what lies
/// under its centre stays visible (a chosen foothold over its default one).
enum class MarkerShape { kDot, kRing, kDiamond, kHollowDiamond, kSquare, kCross, kTriangle };

/// Draws a marker of `shape` centred at `center`, `radius_px` from centre to its outer edge; the
/// hollow shapes and the cross use a stroke of `thickness_px`. Filled shapes get a thin white
/// outline so they stay visible on any background.
void DrawMarker(Canvas& canvas, PixelPoint center, MarkerShape shape, Rgb color, double radius_px,
                double thickness_px = 2.0);

/// One entry of a legend.
struct LegendEntry {
  /// How the entry's symbol looks.
  enum class Symbol { kLine, kDashedLine, kBox, kFilledBox, kArrow, kMarker };
  std::string name{};         ///< Text after the symbol.
  Rgb color{colors::kBlack};  ///< Symbol colour.
  Symbol symbol{Symbol::kLine};
  MarkerShape marker{MarkerShape::kDot};  ///< Used when symbol is kMarker.
  /// With kFilledBox: diagonal hatch lines in this colour over the fill (Canvas::Hatch).
  std::optional<Rgb> hatch{};
};

/// Size of a legend of `entries` laid out in a grid of `columns` entries per row (1 = one
/// column, entries.size() = one row), frame and padding included: {width, height} [px].
std::pair<int, int> LegendSize(const std::vector<LegendEntry>& entries, int columns,
                               const FigureStyle& style = {});

/// The largest number of columns (at least 1) whose legend is at most `max_width_px` wide.
int LegendColumnsToFit(const std::vector<LegendEntry>& entries, int max_width_px,
                       const FigureStyle& style = {});

/// Draws a framed legend (grid of `columns` entries per row) with its top-left corner at (x, y).
void DrawLegend(Canvas& canvas, int x, int y, const std::vector<LegendEntry>& entries, int columns,
                const FigureStyle& style = {});

/// Draws the symbol of `entry` centred at `center`, `size_px` wide.
void DrawLegendSymbol(Canvas& canvas, PixelPoint center, const LegendEntry& entry, int size_px);

}  // namespace foothold
