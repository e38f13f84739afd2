#pragma once
/// @file
/// An RGB8 raster image (what a figure is rasterised to, a camera picture, a decoded PNG) with
/// an atomic PNG writer and the PNG decoder; colours and pixel geometry shared by the figures.
/// Figures are drawn with Cairo (canvas.h); nothing here draws.
///
/// Pixel coordinates: x grows to the right, y grows downwards, and pixel (i, j) is the unit
/// square centred on the continuous point (i, j).

#include <cstdint>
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

  /// Sets pixel (x, y); ignored outside the image.
  void SetPixel(int x, int y, Rgb color);
  /// Fills the whole image.
  void Fill(Rgb color);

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

  int width_{0};
  int height_{0};
  std::vector<std::uint8_t> data_;
};

/// Encodes `image` as a 16-bit greyscale PNG (its values as they are; transparency is not
/// written). Precondition (checked): bit_depth 16 and values sized width x height, both within
/// 1 .. 32768.
std::string EncodeGrayPng16(const GrayImage& image);

}  // namespace foothold
