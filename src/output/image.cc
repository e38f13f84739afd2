#include "foothold/output/image.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <ostream>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/io/png.h"
#include "stb_bridge.h"

namespace foothold {

namespace {

constexpr int kMaxImageSide = kMaxPngSide;

double Clamp01(double v) {
  return std::clamp(v, 0.0, 1.0);
}

/// Distance from p to segment a-b [px].
double DistanceToSegment(PixelPoint p, PixelPoint a, PixelPoint b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  double t = 0.0;
  if (len2 > 0.0) t = std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len2, 0.0, 1.0);
  const double cx = a.x + t * dx - p.x, cy = a.y + t * dy - p.y;
  return std::sqrt(cx * cx + cy * cy);
}

/// Even-odd point-in-polygon test.
bool InsidePolygon(double x, double y, std::span<const PixelPoint> poly) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const PixelPoint& a = poly[i];
    const PixelPoint& b = poly[j];
    if ((a.y > y) != (b.y > y)) {
      const double x_cross = a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (x < x_cross) inside = !inside;
    }
  }
  return inside;
}

/// Replaces bytes stb_easy_font cannot draw (it indexes its tables by c - 32).
std::string Printable(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c != '\n' && (u < 32 || u > 126)) c = '?';
  }
  return out;
}

int LineCount(std::string_view text) {
  return 1 + static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

/// Offsets (in text-local unrotated coordinates, scaled) of the text origin relative to the
/// anchor: the local top-left corner of the first line lies at anchor + (dx, dy).
std::pair<int, int> AnchorOffset(std::string_view text, const TextStyle& style) {
  const int width = Image::TextWidth(text, style.scale);
  const int height = Image::TextHeight(text, style.scale);
  int dx = 0;
  switch (style.align) {
    case TextAlign::kLeft: dx = 0; break;
    case TextAlign::kCenter: dx = -width / 2; break;
    case TextAlign::kRight: dx = -width; break;
  }
  int dy = 0;
  switch (style.baseline) {
    case TextBaseline::kTop: dy = 0; break;
    case TextBaseline::kMiddle: dy = -height / 2; break;
    case TextBaseline::kBottom: dy = -height; break;
  }
  return {dx, dy};
}

/// Calls f(px, py) for each pixel of each glyph quad of `text` drawn at (x, y) with `style`.
template <typename F>
void ForEachGlyphPixelRect(int x, int y, std::string_view text, const TextStyle& style, F&& f) {
  FOOTHOLD_CHECK(style.scale >= 1, "text scale must be >= 1, got " << style.scale);
  const std::string printable = Printable(text);
  const auto [dx, dy] = AnchorOffset(printable, style);
  const int s = style.scale;
  for (const internal::GlyphQuad& q : internal::EasyFontQuads(printable)) {
    // Local (u along the text, v down across it) rectangle in scaled pixels.
    const int u0 = q.x0 * s + dx, u1 = q.x1 * s + dx;
    const int v0 = q.y0 * s + dy, v1 = q.y1 * s + dy;
    if (!style.vertical) {
      f(PixelRect{x + u0, y + v0, u1 - u0, v1 - v0});
    } else {
      // Rotated 90 degrees counter-clockwise: u goes up (-y), v goes right (+x).
      f(PixelRect{x + v0, y - u1 + 1, v1 - v0, u1 - u0});
    }
  }
}

}  // namespace

Rgb Blend(Rgb a, Rgb b, double alpha) {
  const double t = Clamp01(alpha);
  auto mix = [t](std::uint8_t p, std::uint8_t q) {
    return static_cast<std::uint8_t>(std::lround((1.0 - t) * p + t * q));
  };
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

Image::Image(int width, int height, Rgb background) : width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > kMaxImageSide || height > kMaxImageSide) {
    std::ostringstream msg;
    msg << "image size " << width << " x " << height << " is not within 1 .. " << kMaxImageSide
        << " pixels per side.";
    throw InputError(msg.str());
  }
  data_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  Fill(background);
}

Rgb Image::pixel(int x, int y) const {
  FOOTHOLD_CHECK(Contains(x, y), "pixel (" << x << ", " << y << ") outside a " << width_ << " x "
                                           << height_ << " image");
  const std::size_t o = Offset(x, y);
  return {data_[o], data_[o + 1], data_[o + 2]};
}

void Image::SetPixel(int x, int y, Rgb color) {
  if (!Contains(x, y)) return;
  const std::size_t o = Offset(x, y);
  data_[o] = color.r;
  data_[o + 1] = color.g;
  data_[o + 2] = color.b;
}

void Image::BlendPixel(int x, int y, Rgb color, double alpha) {
  if (!Contains(x, y) || !(alpha > 0.0)) return;
  if (alpha >= 1.0) {
    SetPixel(x, y, color);
    return;
  }
  SetPixel(x, y, Blend(pixel(x, y), color, alpha));
}

void Image::Fill(Rgb color) {
  for (std::size_t o = 0; o < data_.size(); o += 3) {
    data_[o] = color.r;
    data_[o + 1] = color.g;
    data_[o + 2] = color.b;
  }
}

void Image::FillRect(const PixelRect& rect, Rgb color) {
  const int x0 = std::max(rect.x, 0), x1 = std::min(rect.x + rect.width, width_);
  const int y0 = std::max(rect.y, 0), y1 = std::min(rect.y + rect.height, height_);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) SetPixel(x, y, color);
  }
}

void Image::DrawRect(const PixelRect& rect, Rgb color, int thickness) {
  if (rect.empty() || thickness <= 0) return;
  const int t = std::min({thickness, rect.width, rect.height});
  FillRect({rect.x, rect.y, rect.width, t}, color);
  FillRect({rect.x, rect.y + rect.height - t, rect.width, t}, color);
  FillRect({rect.x, rect.y, t, rect.height}, color);
  FillRect({rect.x + rect.width - t, rect.y, t, rect.height}, color);
}

void Image::StrokeSegment(PixelPoint a, PixelPoint b, Rgb color, double thickness) {
  if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(b.x) || !std::isfinite(b.y)) {
    return;
  }
  const double half = std::max(thickness, 0.0) / 2.0;
  // Coverage of a pixel = clamp(half + 0.5 - distance): a one-pixel-wide linear ramp at the
  // stroke's edge, full colour within half - 0.5 of the centre line.
  const double reach = half + 0.5;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min(a.x, b.x) - reach)));
  const int x1 = std::min(width_ - 1, static_cast<int>(std::ceil(std::max(a.x, b.x) + reach)));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min(a.y, b.y) - reach)));
  const int y1 = std::min(height_ - 1, static_cast<int>(std::ceil(std::max(a.y, b.y) + reach)));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double d = DistanceToSegment({static_cast<double>(x), static_cast<double>(y)}, a, b);
      const double coverage = std::min(1.0, reach - d);
      if (coverage > 0.0) BlendPixel(x, y, color, coverage);
    }
  }
}

void Image::DrawLine(PixelPoint a, PixelPoint b, Rgb color, double thickness) {
  StrokeSegment(a, b, color, thickness);
}

void Image::DrawDashedLine(PixelPoint a, PixelPoint b, Rgb color, double thickness, double dash,
                           double gap) {
  FOOTHOLD_CHECK(dash > 0.0 && gap >= 0.0, "dash " << dash << " gap " << gap);
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double length = std::sqrt(dx * dx + dy * dy);
  if (!std::isfinite(length)) return;  // an end at infinity: nothing drawable
  if (!(length > 0.0)) {
    StrokeSegment(a, b, color, thickness);
    return;
  }
  const double ux = dx / length, uy = dy / length;
  for (double s = 0.0; s < length; s += dash + gap) {
    const double e = std::min(length, s + dash);
    StrokeSegment({a.x + ux * s, a.y + uy * s}, {a.x + ux * e, a.y + uy * e}, color, thickness);
  }
}

void Image::DrawDashedPolyline(const std::vector<PixelPoint>& points, Rgb color, double thickness,
                               double dash, double gap) {
  FOOTHOLD_CHECK(dash > 0.0 && gap >= 0.0, "dash " << dash << " gap " << gap);
  double phase = 0.0;  // Distance into the current dash+gap period [px].
  for (std::size_t k = 1; k < points.size(); ++k) {
    const PixelPoint a = points[k - 1], b = points[k];
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    if (!(length > 0.0) || !std::isfinite(length)) continue;
    const double ux = (b.x - a.x) / length, uy = (b.y - a.y) / length;
    double s = 0.0;
    while (s < length) {
      const bool in_dash = phase < dash;
      const double left_in_state = (in_dash ? dash : dash + gap) - phase;
      if (in_dash) {
        const double e = std::min(length, s + left_in_state);
        DrawLine({a.x + ux * s, a.y + uy * s}, {a.x + ux * e, a.y + uy * e}, color, thickness);
      }
      if (s + left_in_state < length) {
        // The state ends inside this segment: switch to the next one exactly. (Accumulating
        // `phase += e - s` instead can leave phase a rounding error short of the boundary, too
        // little to move s, and the loop would never end.)
        s += left_in_state;
        phase = in_dash ? dash : 0.0;
      } else {
        phase += length - s;
        s = length;
      }
    }
  }
}

void Image::DrawCircle(PixelPoint center, double radius, Rgb color, double thickness) {
  const double half = std::max(thickness, 0.0) / 2.0;
  const double reach = radius + half + 0.5;
  const int x0 = std::max(0, static_cast<int>(std::floor(center.x - reach)));
  const int x1 = std::min(width_ - 1, static_cast<int>(std::ceil(center.x + reach)));
  const int y0 = std::max(0, static_cast<int>(std::floor(center.y - reach)));
  const int y1 = std::min(height_ - 1, static_cast<int>(std::ceil(center.y + reach)));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double d = std::abs(std::hypot(x - center.x, y - center.y) - radius);
      const double coverage = std::min(1.0, half + 0.5 - d);
      if (coverage > 0.0) BlendPixel(x, y, color, coverage);
    }
  }
}

void Image::FillCircle(PixelPoint center, double radius, Rgb color) {
  const double reach = radius + 0.5;
  const int x0 = std::max(0, static_cast<int>(std::floor(center.x - reach)));
  const int x1 = std::min(width_ - 1, static_cast<int>(std::ceil(center.x + reach)));
  const int y0 = std::max(0, static_cast<int>(std::floor(center.y - reach)));
  const int y1 = std::min(height_ - 1, static_cast<int>(std::ceil(center.y + reach)));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double coverage = std::min(1.0, reach - std::hypot(x - center.x, y - center.y));
      if (coverage > 0.0) BlendPixel(x, y, color, coverage);
    }
  }
}

void Image::DrawArrow(PixelPoint from, PixelPoint to, Rgb color, double thickness,
                      double head_length) {
  const double dx = to.x - from.x, dy = to.y - from.y;
  const double length = std::sqrt(dx * dx + dy * dy);
  if (!(length > 0.0)) return;
  const double ux = dx / length, uy = dy / length;
  const double head = std::min(head_length, length);
  const double half_width = head * 0.45;
  // The shaft stops inside the head so its round cap does not poke out of the tip.
  const PixelPoint base{to.x - ux * head, to.y - uy * head};
  StrokeSegment(from, {base.x + ux * head * 0.3, base.y + uy * head * 0.3}, color, thickness);
  const std::array<PixelPoint, 3> tri{
      to, PixelPoint{base.x - uy * half_width, base.y + ux * half_width},
      PixelPoint{base.x + uy * half_width, base.y - ux * half_width}};
  FillPolygon(tri, color);
}

void Image::DrawPolygon(std::span<const PixelPoint> corners, Rgb color, double thickness) {
  if (corners.empty()) return;
  if (corners.size() == 1) {
    StrokeSegment(corners[0], corners[0], color, thickness);
    return;
  }
  // One pass over the bounding box with the distance to the nearest edge, so the joints are
  // not blended twice.
  const double reach = std::max(thickness, 0.0) / 2.0 + 0.5;
  double min_x = corners[0].x, max_x = corners[0].x, min_y = corners[0].y, max_y = corners[0].y;
  for (const PixelPoint& p : corners) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y);
    max_y = std::max(max_y, p.y);
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(min_x - reach)));
  const int x1 = std::min(width_ - 1, static_cast<int>(std::ceil(max_x + reach)));
  const int y0 = std::max(0, static_cast<int>(std::floor(min_y - reach)));
  const int y1 = std::min(height_ - 1, static_cast<int>(std::ceil(max_y + reach)));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const PixelPoint p{static_cast<double>(x), static_cast<double>(y)};
      double d = 1e300;
      for (std::size_t i = 0; i < corners.size(); ++i) {
        d = std::min(d, DistanceToSegment(p, corners[i], corners[(i + 1) % corners.size()]));
      }
      const double coverage = std::min(1.0, reach - d);
      if (coverage > 0.0) BlendPixel(x, y, color, coverage);
    }
  }
}

void Image::FillPolygon(std::span<const PixelPoint> corners, Rgb color) {
  if (corners.size() < 3) return;
  double min_x = corners[0].x, max_x = corners[0].x, min_y = corners[0].y, max_y = corners[0].y;
  for (const PixelPoint& p : corners) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y);
    max_y = std::max(max_y, p.y);
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(min_x)));
  const int x1 = std::min(width_ - 1, static_cast<int>(std::ceil(max_x)));
  const int y0 = std::max(0, static_cast<int>(std::floor(min_y)));
  const int y1 = std::min(height_ - 1, static_cast<int>(std::ceil(max_y)));
  constexpr int kSub = 4;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      int hits = 0;
      for (int sy = 0; sy < kSub; ++sy) {
        for (int sx = 0; sx < kSub; ++sx) {
          const double px = x - 0.5 + (sx + 0.5) / kSub;
          const double py = y - 0.5 + (sy + 0.5) / kSub;
          if (InsidePolygon(px, py, corners)) ++hits;
        }
      }
      if (hits > 0) BlendPixel(x, y, color, static_cast<double>(hits) / (kSub * kSub));
    }
  }
}

void Image::DrawText(int x, int y, std::string_view text, Rgb color, const TextStyle& style) {
  if (style.halo) {
    ForEachGlyphPixelRect(x, y, text, style, [&](const PixelRect& r) {
      FillRect({r.x - 1, r.y - 1, r.width + 2, r.height + 2}, *style.halo);
    });
  }
  ForEachGlyphPixelRect(x, y, text, style, [&](const PixelRect& r) { FillRect(r, color); });
}

PixelRect Image::TextBounds(int x, int y, std::string_view text, const TextStyle& style) {
  bool any = false;
  int min_x = 0, min_y = 0, max_x = 0, max_y = 0;  // exclusive max
  ForEachGlyphPixelRect(x, y, text, style, [&](const PixelRect& r) {
    if (r.empty()) return;
    if (!any) {
      min_x = r.x;
      min_y = r.y;
      max_x = r.x + r.width;
      max_y = r.y + r.height;
      any = true;
      return;
    }
    min_x = std::min(min_x, r.x);
    min_y = std::min(min_y, r.y);
    max_x = std::max(max_x, r.x + r.width);
    max_y = std::max(max_y, r.y + r.height);
  });
  if (!any) return PixelRect{x, y, 0, 0};
  const int h = style.halo ? 1 : 0;
  return PixelRect{min_x - h, min_y - h, max_x - min_x + 2 * h, max_y - min_y + 2 * h};
}

int Image::TextWidth(std::string_view text, int scale) {
  const std::string printable = Printable(text);
  int widest = 0;
  std::size_t start = 0;
  while (start <= printable.size()) {
    std::size_t end = printable.find('\n', start);
    if (end == std::string::npos) end = printable.size();
    const std::string_view line(printable.data() + start, end - start);
    // stb_easy_font's advance includes a one-pixel gap after the last letter.
    if (!line.empty()) widest = std::max(widest, internal::EasyFontWidth(line) - 1);
    start = end + 1;
  }
  return widest * scale;
}

int Image::TextHeight(std::string_view text, int scale) {
  return ((LineCount(text) - 1) * text_metrics::kLineHeight + text_metrics::kCapHeight) * scale;
}

std::string Image::EncodePng() const {
  FOOTHOLD_CHECK(width_ > 0 && height_ > 0, "cannot encode an empty image");
  std::string png = internal::EncodePngRgb8(width_, height_, data_.data());
  FOOTHOLD_CHECK(!png.empty(),
                 "PNG encoding of a " << width_ << " x " << height_ << " image failed");
  return png;
}

void Image::SavePng(const std::string& path) const {
  const std::string png = EncodePng();
  WriteFileAtomically(path, [&](std::ostream& out) {
    out.write(png.data(), static_cast<std::streamsize>(png.size()));
  });
}

Image Image::DecodePng(std::string_view bytes, const std::string& what) {
  Rgb8Pixels decoded = DecodeRgb8Png(bytes, what);
  Image image(decoded.width, decoded.height);
  image.data_ = std::move(decoded.rgb);
  return image;
}

Image Image::LoadPng(const std::string& path) {
  return DecodePng(ReadWholeFile(path, "PNG image"), "PNG image '" + path + "'");
}

std::string EncodeGrayPng16(const GrayImage& image) {
  FOOTHOLD_CHECK(image.bit_depth == 16 && image.width > 0 && image.height > 0 &&
                     image.width <= kMaxImageSide && image.height <= kMaxImageSide &&
                     image.values.size() == image.pixel_count(),
                 "cannot encode a " << image.width << " x " << image.height << " image of "
                                    << image.bit_depth << " bits with " << image.values.size()
                                    << " values as a 16-bit PNG");
  std::string png = internal::EncodePngGray16(image.width, image.height, image.values.data());
  FOOTHOLD_CHECK(!png.empty(), "16-bit PNG encoding of a " << image.width << " x " << image.height
                                                           << " image failed");
  return png;
}

}  // namespace foothold
