#pragma once
/// @file
/// Figures drawn with Cairo: a `Canvas` that records anti-aliased shapes and text (DejaVu Sans,
/// read from its TrueType file through FreeType), and the `Figure` it finishes into, which is
/// rasterised to PNG or written as SVG for a page.
///
/// Coordinates are pixels with the convention of image.h: pixel (i, j) is the unit square
/// centred on the continuous point (i, j), so a 1 px line at an integer row covers that row and
/// `FillRect({x, y, w, h})` covers exactly those pixels. Everything outside the canvas (or the
/// current clip) is cut off; drawing is never an error.

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/output/image.h"

struct _cairo;  // cairo_t of <cairo.h>, kept out of the public headers

namespace foothold {

/// Horizontal placement of text relative to its anchor point.
enum class TextAlign { kLeft, kCenter, kRight };
/// Vertical placement of text relative to its anchor point: the anchor is the top of the
/// capitals of the first line, the middle of the capitals (one line) / of the block (several
/// lines), or the baseline of the last line (descenders hang below it).
enum class TextBaseline { kTop, kMiddle, kBottom };

/// How DrawText lays out a string.
struct TextStyle {
  double size_px{15.0};                       ///< Font size (the em square) [px].
  TextAlign align{TextAlign::kLeft};          ///< Horizontal anchor.
  TextBaseline baseline{TextBaseline::kTop};  ///< Vertical anchor.
  /// Rotated 90 degrees counter-clockwise (reads bottom to top), for y-axis labels. The
  /// alignment then applies along the text direction (kLeft = text starts at the anchor and
  /// goes up) and the baseline across it.
  bool vertical{false};
  /// When set, the glyphs are first stroked 3 px wide in this colour: an outline that keeps
  /// text legible over an image.
  std::optional<Rgb> halo{};
};

/// The capital height of the figure font at `size_px`, about 0.73 of it [px].
double CapHeight(double size_px);
/// The distance between the baselines of two lines of text at `size_px` [px].
double LineHeight(double size_px);
/// How far descenders (g, j, p, q, y) reach below the baseline at `size_px` [px].
double Descent(double size_px);
/// Advance width of the longest line of `text` at `size_px`, rounded up [px].
int TextWidth(std::string_view text, double size_px);
/// Height of `text` at `size_px` from the top of the capitals of the first line to the baseline
/// of the last, rounded up [px] (descenders excluded).
int TextHeight(std::string_view text, double size_px);
/// The pixels DrawText(x, y, text, ..., style) may cover: the lines' advance widths, from the
/// capitals' top to the descenders' bottom, widened by the halo; empty for empty text.
PixelRect TextBounds(double x, double y, std::string_view text, const TextStyle& style = {});

/// A dash pattern: `on` px drawn, `off` px left out, starting with a dash.
struct Dash {
  double on{6.0};
  double off{4.0};
};

/// A rectangle of continuous pixel coordinates [px]: its edges, x0 < x1, y0 < y1.
struct PixelBox {
  double x0{0.0}, y0{0.0}, x1{0.0}, y1{0.0};
};

/// One string a figure shows, where it was drawn (for the SVG's text layer and for tests).
struct FigureText {
  std::string text;     ///< One line of text as drawn.
  double x{0.0};        ///< Start of its baseline [px].
  double y{0.0};        ///< [px].
  double size_px{0.0};  ///< Font size [px].
  bool vertical{false};
};

/// One recorded drawing operation, replayed on a Cairo context.
using DrawOp = std::function<void(_cairo*)>;

/// A finished drawing: the operations a Canvas recorded, replayed onto a raster (PNG) or into
/// Cairo's SVG surface. Copies share the recording.
class Figure {
 public:
  /// An empty 0 x 0 figure (Rasterize and ToSvg throw InternalError on it).
  Figure() = default;

  int width() const { return width_; }    ///< [px].
  int height() const { return height_; }  ///< [px].
  /// Every line of text drawn, in drawing order.
  const std::vector<FigureText>& texts() const { return texts_; }
  /// True when some line of text equals `text`.
  bool HasText(std::string_view text) const;

  /// The figure as RGB8 pixels, width x height.
  Image Rasterize() const;
  /// PNG bytes of Rasterize().
  std::string EncodePng() const;
  /// Writes the PNG to `path` atomically; InputError naming `path` when it cannot be written.
  void SavePng(const std::string& path) const;
  /// The figure as one `<svg>` element (no XML declaration) for a page: sized in px, its ids
  /// numbered in order with `id_prefix` (so several figures share a page, and the same figure
  /// gives the same bytes), map rasters drawn pixelated, and the text as an invisible `<text>`
  /// layer over the glyph outlines (found by a page search, read by screen readers).
  std::string ToSvg(std::string_view id_prefix) const;

 private:
  friend class Canvas;
  std::shared_ptr<const std::vector<DrawOp>> ops_;
  int width_{0};
  int height_{0};
  std::vector<FigureText> texts_;
};

/// Records drawing for a Figure: each call is kept as an operation (its arguments copied) and
/// drawn when the figure is rasterised or written as SVG. Not copyable; Finish hands the
/// recording over.
class Canvas {
 public:
  /// A width x height canvas filled with `background`. InputError unless 0 < width, height <=
  /// 32768.
  Canvas(int width, int height, Rgb background = colors::kWhite);
  ~Canvas() = default;
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  int width() const { return width_; }    ///< [px].
  int height() const { return height_; }  ///< [px].

  /// Fills the pixels of `rect`.
  void FillRect(const PixelRect& rect, Rgb color);
  /// Fills the continuous rectangle `box`.
  void FillBox(const PixelBox& box, Rgb color);
  /// Draws the outline of `rect`, `thickness` pixels wide, inside the rectangle.
  void DrawRect(const PixelRect& rect, Rgb color, int thickness = 1);
  /// Line of width `thickness` [px] with round caps from `a` to `b`, dashed when `dash` is set.
  void DrawLine(PixelPoint a, PixelPoint b, Rgb color, double thickness = 1.0,
                std::optional<Dash> dash = std::nullopt);
  /// The polyline through `points` (round joins), dashed with the phase carried across
  /// vertices when `dash` is set. Segments with a non-finite end are left out.
  void DrawPolyline(const std::vector<PixelPoint>& points, Rgb color, double thickness = 1.0,
                    std::optional<Dash> dash = std::nullopt);
  /// Circle outline of radius `radius` [px] (centre of the stroke), `thickness` [px] wide.
  void DrawCircle(PixelPoint center, double radius, Rgb color, double thickness = 1.0);
  /// Filled disc of radius `radius` [px].
  void FillCircle(PixelPoint center, double radius, Rgb color);
  /// Arrow from `from` to `to`: a line of width `thickness` and a filled triangular head of
  /// length `head_length` [px] whose tip is at `to`.
  void DrawArrow(PixelPoint from, PixelPoint to, Rgb color, double thickness = 2.0,
                 double head_length = 12.0);
  /// Closed polygon outline through `corners`, `thickness` wide, mitred corners.
  void DrawPolygon(std::span<const PixelPoint> corners, Rgb color, double thickness = 1.0);
  /// Filled polygon (even-odd rule).
  void FillPolygon(std::span<const PixelPoint> corners, Rgb color);
  /// Diagonal stripes ("/", 2 px wide, one every 6 px along x) in `color` over the union of
  /// `boxes`, e.g. a class of map cells.
  void Hatch(std::span<const PixelBox> boxes, Rgb color);
  /// Draws `raster` scaled to fill `area` with each of its pixels a sharp block (nearest
  /// neighbour), e.g. one pixel per map cell.
  void DrawRaster(const Image& raster, const PixelBox& area);
  /// Draws `text` (printable ASCII and '\n'; any other byte is drawn as '?') anchored at (x, y).
  void DrawText(double x, double y, std::string_view text, Rgb color, const TextStyle& style = {});

  /// Limits later drawing to `rect` (intersected with any clip already set) until PopClip.
  void PushClip(const PixelRect& rect);
  /// Ends the last PushClip.
  void PopClip();

  /// The recording as a Figure; the canvas must not be drawn on afterwards.
  Figure Finish();

 private:
  void Record(DrawOp op);

  std::shared_ptr<std::vector<DrawOp>> ops_;
  std::vector<FigureText> texts_;
  int width_{0};
  int height_{0};
};

}  // namespace foothold
