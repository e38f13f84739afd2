#pragma once
/// @file
/// Top view of an elevation map as a figure (like the paper's Fig. 10 and Fig. 11b): elevation
/// as colour with its colour bar, axes in metres, and generic overlays given in world
/// coordinates (body centre, heading, default footholds, candidate regions, chosen footholds,
/// a per-cell scalar such as the normalised cost, and any extra points, polygons and arrows).

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "foothold/map/elevation_map.h"
#include "foothold/report/color_map.h"
#include "foothold/report/image.h"
#include "foothold/report/plot_axes.h"

namespace foothold {

/// A marker at a world point.
struct MapPointOverlay {
  Eigen::Vector2d p_W{0.0, 0.0};  ///< Position in the map's world frame [m].
  Rgb color{colors::kBlack};
  MarkerShape shape{MarkerShape::kDot};
  double radius_px{6.0};  ///< Marker size [px].
  std::string text{};     ///< Optional text drawn beside the marker, e.g. "LF".
  std::string legend{};   ///< Legend entry (the first marker of each name only).
};

/// A closed polygon outline with world corners, e.g. a rotated candidate rectangle.
struct MapPolygonOverlay {
  std::vector<Eigen::Vector2d> corners_W{};  ///< Corners in order [m] (at least 2).
  Rgb color{colors::kBlack};
  double thickness_px{2.0};
  std::string legend{};  ///< Legend entry (first polygon of each name only).
};

/// An arrow between two world points.
struct MapArrowOverlay {
  Eigen::Vector2d from_W{0.0, 0.0};  ///< Tail [m].
  Eigen::Vector2d to_W{0.0, 0.0};    ///< Tip [m].
  Rgb color{colors::kBlack};
  double thickness_px{3.0};
  std::string legend{};  ///< Legend entry (first arrow of each name only).
};

/// A scalar per map cell drawn over the elevation where it is finite, with its own colour map
/// and colour bar (e.g. the normalised cost of Fig. 11b).
struct CellScalarOverlay {
  /// One value per cell in GridGeometry::Linear order (size cols * rows); NaN = not shown
  /// (the elevation shows through).
  std::vector<double> values{};
  double min{0.0};  ///< Value at the colour map's start.
  double max{1.0};  ///< Value at the colour map's end (> min).
  ColorMapKind kind{ColorMapKind::kTurbo};
  std::string title{"normalised cost"};  ///< Colour-bar title.
};

/// What RenderElevationMapFigure draws. The named overlays use the paper's Fig. 10 styling;
/// `points`, `polygons` and `arrows` take anything else.
struct MapFigureOptions {
  std::string title{};    ///< Above the map; empty = none.
  int plot_size_px{640};  ///< Length of the map area's longer side [px].
  ColorMapKind elevation_colors{ColorMapKind::kViridis};
  /// Elevation at the colour map's ends [m]; default the map's valid min and max (a flat map
  /// gets +-5 mm around its height so the bar has a span).
  std::optional<AxisRange> elevation_range{};
  FigureStyle style;

  std::optional<Eigen::Vector2d> body_center_W{};  ///< Robot body centre: green ring [m].
  std::optional<double> heading_rad{};  ///< Walking direction from +x: green arrow at the centre.
  double heading_arrow_length_m{0.3};   ///< Length of the heading arrow [m].
  std::vector<Eigen::Vector2d> default_footholds_W{};  ///< Red dots [m].
  /// Text beside each default foothold (empty or one per foothold), e.g. "LF".
  std::vector<std::string> default_foothold_labels{};
  /// Candidate regions as 4 world corners each, in order [m]: red outlines.
  std::vector<std::array<Eigen::Vector2d, 4>> candidate_regions_W{};
  std::vector<Eigen::Vector2d> chosen_footholds_W{};  ///< Chosen footholds: magenta diamonds [m].
  std::optional<CellScalarOverlay> cell_overlay{};    ///< Per-cell scalar, e.g. normalised cost.

  std::vector<MapPolygonOverlay> polygons{};  ///< Extra outlines, drawn before the markers.
  std::vector<MapArrowOverlay> arrows{};      ///< Extra arrows.
  std::vector<MapPointOverlay> points{};      ///< Extra markers, drawn last.
  bool legend{true};  ///< One legend under the map for everything drawn (and invalid cells).
};

/// Renders the figure. Throws InputError when the map has no cells, plot_size_px is not in
/// 16 .. 8192, the cell overlay's size differs from the map's cell count or its range is empty,
/// or a label list has the wrong length.
Image RenderElevationMapFigure(const ElevationMap& map, const MapFigureOptions& options);

/// The world-to-pixel map RenderElevationMapFigure uses for `map` and `options` (the map area
/// in figure pixels), so a caller can locate world points in the image.
PlotTransform ElevationFigureTransform(const ElevationMap& map, const MapFigureOptions& options);

}  // namespace foothold
