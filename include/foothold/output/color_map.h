#pragma once
/// @file
/// Colour maps for scalar fields (elevation, normalised cost) and a labelled vertical colour bar.

#include <string>

#include "foothold/output/canvas.h"

namespace foothold {

/// Which colour map to use.
enum class ColorMapKind {
  /// Perceptually uniform dark purple - blue - green - yellow (matplotlib's viridis), for
  /// elevation.
  kViridis,
  /// A turbo-like rainbow, dark blue - cyan - green - yellow - red - dark red, for costs: low
  /// cost reads as cool, high cost as hot, like the cost map of the paper's Fig. 11.
  kTurbo,
};

/// Colour drawn for an invalid cell or a NaN value: a neutral gray that neither map produces.
inline constexpr Rgb kInvalidColor{150, 150, 150};

/// Colour of t in [0, 1] on `kind`; values outside [0, 1] take the nearest end's colour and NaN
/// gives kInvalidColor.
Rgb ColorMap(double t, ColorMapKind kind = ColorMapKind::kViridis);

/// Colour of `value` with `min` at the map's start and `max` at its end (a degenerate range
/// maps everything to the middle); NaN gives kInvalidColor.
Rgb ColorMapRange(double value, double min, double max, ColorMapKind kind = ColorMapKind::kViridis);

/// A vertical colour bar: the gradient (min at the bottom), a frame, ticks with labels on its
/// right and a title above it, starting at the bar's left edge.
struct ColorBarOptions {
  double min{0.0};  ///< Value at the bottom end.
  double max{1.0};  ///< Value at the top end.
  ColorMapKind kind{ColorMapKind::kViridis};
  std::string title{};      ///< Drawn above the bar, e.g. "elevation [m]".
  double label_size{15.0};  ///< Font size of the tick labels and title [px].
  Rgb text_color{colors::kBlack};
};

/// Draws a colour bar whose gradient fills `bar` (the title goes above and the tick labels to
/// the right of it, outside `bar`).
void DrawColorBar(Canvas& canvas, const PixelRect& bar, const ColorBarOptions& options);

/// Total width DrawColorBar uses from the bar's left edge: the bar, its tick labels and its
/// title, whichever reaches furthest right [px].
int ColorBarWidth(const ColorBarOptions& options, int bar_width_px, int bar_height_px);

/// Height the title of DrawColorBar takes above the bar, gap included [px]; 0 without a title.
int ColorBarTitleHeight(const ColorBarOptions& options);

}  // namespace foothold
