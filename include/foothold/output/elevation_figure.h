#pragma once
/// @file
/// Top view of an elevation map as a figure (like the paper's Fig. 10 and Fig. 11b): elevation
/// as colour with its colour bar, axes in metres, and generic overlays given in world
/// coordinates (body centre, heading, default footholds, candidate regions, chosen footholds,
/// a per-cell scalar such as the normalised cost, and any extra points, polygons and arrows).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "foothold/output/color_map.h"
#include "foothold/output/plot_axes.h"
#include "foothold/perception/elevation_map.h"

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

/// One class of a CellCategoryOverlay: a fill colour, optionally hatched, and its legend text.
struct CellCategory {
  std::string name{};  ///< Legend text, e.g. "excluded: curvature"; empty = no legend entry.
  Rgb color{colors::kDarkGray};
  std::optional<Rgb> hatch{};  ///< Diagonal stripes in this colour over the fill (Canvas::Hatch).
};

/// Cells painted by class over the elevation and the scalar overlay, e.g. the excluded cells of
/// a selection or the valid flag of Eq. 11. Only classes that some drawn cell has get a legend
/// entry.
struct CellCategoryOverlay {
  /// One class index per cell in GridGeometry::Linear order (size cols * rows); -1 = not
  /// painted (what lies below shows through).
  std::vector<std::int16_t> category{};
  std::vector<CellCategory> categories{};  ///< The classes the indices refer to.
};

/// A colour per cell over everything but the categories, e.g. a normal vector as RGB.
struct CellColorOverlay {
  /// One per cell in GridGeometry::Linear order (size cols * rows); nullopt = not painted.
  std::vector<std::optional<Rgb>> colors{};
};

/// The world rectangle a figure shows [m], e.g. to zoom in on the robot. It is widened to whole
/// cells and clipped to the map.
struct MapWindow {
  AxisRange x;  ///< x extent [m].
  AxisRange y;  ///< y extent [m].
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
  std::vector<Eigen::Vector2d> default_footholds_W{};  ///< Red dots, drawn over everything [m].
  /// Text beside each default foothold (empty or one per foothold), e.g. "LF".
  std::vector<std::string> default_foothold_labels{};
  /// Candidate regions as 4 world corners each, in order [m]: red outlines.
  std::vector<std::array<Eigen::Vector2d, 4>> candidate_regions_W{};
  /// Text beside each candidate region (empty or one per region), e.g. "LF": outside the
  /// region at the middle of a side, away from its corners, clear of every region and label
  /// (PlaceRegionLabel).
  std::vector<std::string> candidate_region_labels{};
  /// Chosen footholds: hollow magenta diamonds, so that a default foothold under one stays
  /// visible at any distance [m].
  std::vector<Eigen::Vector2d> chosen_footholds_W{};
  std::optional<CellScalarOverlay> cell_overlay{};       ///< Per-cell scalar, e.g. normalised cost.
  std::optional<CellColorOverlay> cell_colors{};         ///< Per-cell colour, over cell_overlay.
  std::optional<CellCategoryOverlay> cell_categories{};  ///< Per-cell class, drawn on top.
  /// Colour valid cells by elevation and draw its colour bar; false = only the cell overlays
  /// are drawn, every other cell in kInvalidColor.
  bool draw_elevation{true};
  /// Legend text of the cells drawn in kInvalidColor (the entry appears when there is one).
  std::string invalid_legend{"no data"};
  /// Part of the map to draw; default the whole map. The default elevation range is then the
  /// range in the window.
  std::optional<MapWindow> window{};

  std::vector<MapPolygonOverlay> polygons{};  ///< Extra outlines, drawn before the markers.
  std::vector<MapArrowOverlay> arrows{};      ///< Extra arrows.
  std::vector<MapPointOverlay> points{};      ///< Extra markers, drawn last.
  bool legend{true};  ///< One legend under the map for everything drawn (and invalid cells).
};

/// Renders the figure. Throws InputError when the map has no cells, plot_size_px is not in
/// 16 .. 8192, a cell overlay's size differs from the map's cell count, the scalar overlay's
/// range is empty, a category index has no class, a label list has the wrong length, or the
/// window is empty or misses the map.
Figure RenderElevationMapFigure(const ElevationMap& map, const MapFigureOptions& options);

/// Where the text of a marker goes: its anchor and style for Canvas::DrawText and the pixels it
/// covers (halo included).
struct LabelPlacement {
  int x{0};         ///< Anchor column [px].
  int y{0};         ///< Anchor row [px].
  TextStyle style;  ///< Alignment, scale and halo.
  PixelRect box;    ///< Pixels the text covers.
};

/// Places `text` beside a marker at `at`: up and to the left by `offset_px` (chosen footholds
/// and headings tend to lie ahead, to the right), else up-right, down-left or down-right,
/// whichever first lies inside `bounds`; when none does, the first is shifted into `bounds`
/// (its top-left corner kept inside when the text is larger than `bounds`).
LabelPlacement PlaceMarkerLabel(PixelPoint at, double offset_px, const std::string& text,
                                const PixelRect& bounds, const FigureStyle& style = {});

/// Places `text` outside the convex polygon `region` [px]: centred beyond the middle of one of
/// its sides, `gap_px` out, trying the sides facing away from `away_from` first; the first
/// place inside `bounds` that overlaps neither a polygon of `obstacles` nor a box of `taken`
/// wins, else the first place inside `bounds`, else the first side's (shifted into `bounds`).
LabelPlacement PlaceRegionLabel(std::span<const PixelPoint> region, PixelPoint away_from,
                                double gap_px, const std::string& text, const PixelRect& bounds,
                                const std::vector<std::vector<PixelPoint>>& obstacles,
                                const std::vector<PixelRect>& taken, const FigureStyle& style = {});

/// The pixel boxes, in figure coordinates, of the labels RenderElevationMapFigure draws
/// (candidate region labels, default foothold labels, then point texts), all inside the map
/// area. Throws as RenderElevationMapFigure.
std::vector<PixelRect> ElevationFigureLabelBoxes(const ElevationMap& map,
                                                 const MapFigureOptions& options);

/// The world-to-pixel map RenderElevationMapFigure uses for `map` and `options` (the map area
/// in figure pixels), so a caller can locate world points in the image.
PlotTransform ElevationFigureTransform(const ElevationMap& map, const MapFigureOptions& options);

}  // namespace foothold
