#pragma once
/// @file
/// An RGB8 raster canvas with the few drawing primitives the figures need: rectangles,
/// anti-aliased lines, circles, arrows and polygons, and bitmap text (stb_easy_font), plus an
/// atomic PNG writer.
///
/// Pixel coordinates: x grows to the right, y grows downwards, and pixel (i, j) is the unit
/// square centred on the continuous point (i, j). A shape drawn at integer coordinates therefore
/// covers the pixel whose index equals those coordinates. Everything that falls outside the
/// canvas is clipped (drawing is never an error).

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/io/gray_image.h"
#include "foothold/io/png.h"

namespace foothold {

/// An 8-bit sRGB colour.
struct Rgb {
  std::uint8_t r{0};  ///< Red, 0-255.
  std::uint8_t g{0};  ///< Green, 0-255.
  std::uint8_t b{0};  ///< Blue, 0-255.

  friend bool operator==(const Rgb&, const Rgb&) = default;
};

/// A few named colours used by the figures (a colour-blind friendly set where it matters).
namespace colors {
inline constexpr Rgb kWhite{255, 255, 255};
inline constexpr Rgb kBlack{0, 0, 0};
inline constexpr Rgb kDarkGray{70, 70, 70};
inline constexpr Rgb kGridGray{225, 225, 225};
inline constexpr Rgb kRed{220, 30, 30};
inline constexpr Rgb kGreen{20, 170, 50};
inline constexpr Rgb kBlue{30, 90, 200};
inline constexpr Rgb kOrange{240, 140, 20};
inline constexpr Rgb kPurple{140, 60, 170};
inline constexpr Rgb kMagenta{230, 40, 200};
inline constexpr Rgb kCyan{0, 190, 220};
}  // namespace colors

/// Linear blend (1 - alpha) a + alpha b, rounded; alpha in [0, 1] (clamped).
Rgb Blend(Rgb a, Rgb b, double alpha);

/// A point in continuous pixel coordinates [px] (see the file comment for the convention).
struct PixelPoint {
  double x{0.0};  ///< Right [px].
  double y{0.0};  ///< Down [px].
};

/// An axis-aligned rectangle of whole pixels: columns x .. x + width - 1, rows y .. y + height - 1.
struct PixelRect {
  int x{0};       ///< Left column.
  int y{0};       ///< Top row.
  int width{0};   ///< Number of columns (>= 0).
  int height{0};  ///< Number of rows (>= 0).

  int right() const { return x + width - 1; }    ///< Last column inside.
  int bottom() const { return y + height - 1; }  ///< Last row inside.
  bool empty() const { return width <= 0 || height <= 0; }
  /// True when pixel (px, py) lies inside.
  bool Contains(int px, int py) const {
    return px >= x && py >= y && px < x + width && py < y + height;
  }
  friend bool operator==(const PixelRect&, const PixelRect&) = default;
};

/// Horizontal placement of text relative to its anchor point.
enum class TextAlign { kLeft, kCenter, kRight };
/// Vertical placement of text relative to its anchor point: the anchor is the top of the first
/// line, the middle of the capital letters (one line) / of the block (several lines), or the
/// baseline of the last line (descenders hang below it).
enum class TextBaseline { kTop, kMiddle, kBottom };

/// How DrawText lays out a string.
struct TextStyle {
  int scale{1};                               ///< Integer magnification; 1 = 7 px capitals.
  TextAlign align{TextAlign::kLeft};          ///< Horizontal anchor.
  TextBaseline baseline{TextBaseline::kTop};  ///< Vertical anchor.
  /// Rotated 90 degrees counter-clockwise (reads bottom to top), for y-axis labels. The
  /// alignment then applies along the text direction (kLeft = text starts at the anchor and
  /// goes up) and the baseline across it.
  bool vertical{false};
  /// When set, the glyphs are first drawn in this colour shifted by one pixel in each of the
  /// 8 directions: a one-pixel outline that keeps text legible over an image.
  std::optional<Rgb> halo{};
};

/// Layout constants of the stb_easy_font glyphs at scale 1 [px].
namespace text_metrics {
inline constexpr int kCapHeight = 7;    ///< Height of capitals and digits.
inline constexpr int kDescender = 2;    ///< Extra depth of g, j, p, q, y below the baseline.
inline constexpr int kLineHeight = 12;  ///< Distance between lines.
}  // namespace text_metrics

/// An RGB8 image, row-major, 3 bytes per pixel.
class Image {
 public:
  /// An empty 0 x 0 image.
  Image() = default;
  /// A width x height image filled with `background`. Throws InputError unless
  /// 0 < width, height <= 32768.
  Image(int width, int height, Rgb background = colors::kWhite);

  int width() const { return width_; }    ///< Columns [px].
  int height() const { return height_; }  ///< Rows [px].
  /// Interleaved RGB bytes, row-major, size width * height * 3.
  const std::vector<std::uint8_t>& data() const { return data_; }

  /// True when pixel (x, y) lies on the canvas.
  bool Contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  /// Colour of pixel (x, y); precondition Contains(x, y) (checked).
  Rgb pixel(int x, int y) const;

  /// Sets pixel (x, y); ignored outside the canvas.
  void SetPixel(int x, int y, Rgb color);
  /// Mixes `color` into pixel (x, y) with opacity alpha in [0, 1]; ignored outside the canvas.
  void BlendPixel(int x, int y, Rgb color, double alpha);
  /// Fills the whole canvas.
  void Fill(Rgb color);

  /// Fills the pixels of `rect` (clipped to the canvas).
  void FillRect(const PixelRect& rect, Rgb color);
  /// Draws the outline of `rect`, `thickness` pixels wide, inside the rectangle.
  void DrawRect(const PixelRect& rect, Rgb color, int thickness = 1);

  /// Anti-aliased line of width `thickness` [px] with round caps from `a` to `b`. The end
  /// points' pixels get the full colour.
  void DrawLine(PixelPoint a, PixelPoint b, Rgb color, double thickness = 1.0);
  /// Dashed line: `dash` [px] drawn, `gap` [px] left out, starting with a dash at `a`.
  void DrawDashedLine(PixelPoint a, PixelPoint b, Rgb color, double thickness = 1.0,
                      double dash = 6.0, double gap = 4.0);
  /// The polyline through `points` dashed (`dash` [px] drawn, `gap` [px] left out, starting
  /// with a dash), the dash phase carried across vertices. Segments with a non-finite end are
  /// left out.
  void DrawDashedPolyline(const std::vector<PixelPoint>& points, Rgb color, double thickness = 1.0,
                          double dash = 8.0, double gap = 5.0);
  /// Anti-aliased circle outline of radius `radius` [px] (centre of the stroke) and width
  /// `thickness` [px].
  void DrawCircle(PixelPoint center, double radius, Rgb color, double thickness = 1.0);
  /// Anti-aliased filled disc of radius `radius` [px].
  void FillCircle(PixelPoint center, double radius, Rgb color);
  /// Arrow from `from` to `to`: a line of width `thickness` and a filled triangular head of
  /// length `head_length` [px] whose tip is at `to`.
  void DrawArrow(PixelPoint from, PixelPoint to, Rgb color, double thickness = 2.0,
                 double head_length = 12.0);
  /// Closed polygon outline (e.g. a rotated rectangle) through `corners`, width `thickness`.
  void DrawPolygon(std::span<const PixelPoint> corners, Rgb color, double thickness = 1.0);
  /// Filled polygon (even-odd rule), anti-aliased by 4 x 4 supersampling.
  void FillPolygon(std::span<const PixelPoint> corners, Rgb color);

  /// Draws `text` (printable ASCII and '\n'; any other byte is drawn as '?') anchored at
  /// (x, y) [px]. Glyph pixels get exactly `color` (no anti-aliasing).
  void DrawText(int x, int y, std::string_view text, Rgb color, const TextStyle& style = {});
  /// The smallest rectangle containing every pixel DrawText(x, y, text, ..., style) sets; empty
  /// for text without ink (spaces).
  static PixelRect TextBounds(int x, int y, std::string_view text, const TextStyle& style = {});
  /// Advance width of the longest line of `text` at `scale` [px] (what the text occupies along
  /// its direction, without the trailing letter gap).
  static int TextWidth(std::string_view text, int scale = 1);
  /// Height of `text` at `scale` from the top of the first line to the baseline of the last
  /// [px] (descenders excluded).
  static int TextHeight(std::string_view text, int scale = 1);

  /// Encodes the image as PNG bytes.
  std::string EncodePng() const;
  /// Writes the image as PNG to `path` atomically (no partial file); throws InputError naming
  /// `path` when it cannot be written.
  void SavePng(const std::string& path) const;
  /// Decodes PNG bytes (grey, grey-alpha, RGB or RGBA, 8 bit; alpha is dropped; a 16-bit file is
  /// reduced to 8 bits). Throws InputError naming `what` when the bytes are not such a PNG or
  /// exceed 32768 px a side or 2^26 pixels. DecodeGrayPng keeps 16 bits.
  static Image DecodePng(std::string_view bytes, const std::string& what);
  /// Reads and decodes the PNG file `path`; throws InputError naming `path` when it cannot be
  /// read or is not a PNG DecodePng accepts.
  static Image LoadPng(const std::string& path);

 private:
  std::size_t Offset(int x, int y) const {
    return (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
            static_cast<std::size_t>(x)) *
           3;
  }
  /// Coverage-based stroke of segment a-b (helper of DrawLine / DrawPolygon).
  void StrokeSegment(PixelPoint a, PixelPoint b, Rgb color, double thickness);

  int width_{0};
  int height_{0};
  std::vector<std::uint8_t> data_;
};

/// Encodes `image` as a 16-bit greyscale PNG (its values as they are; transparency is not
/// written). Precondition (checked): bit_depth 16 and values sized width x height, both within
/// 1 .. 32768.
std::string EncodeGrayPng16(const GrayImage& image);

}  // namespace foothold
