#include "foothold/output/canvas.h"

#include <cairo-ft.h>
#include <cairo.h>
#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>
#include <sstream>

#include "figure_font.h"
#include "foothold/base/error.h"

namespace foothold {

namespace internal {

namespace {

// The face of FOOTHOLD_FONT_FILE (found when configuring, docs/REPORT.md "How figures are
// drawn"), read once and kept, with its FreeType library, for the life of the program.
cairo_font_face_t* FigureFontFace() {
  static std::mutex mutex;
  static cairo_font_face_t* face = nullptr;
  const std::lock_guard<std::mutex> lock(mutex);
  if (face != nullptr) return face;
  static FT_Library library = nullptr;
  if (library == nullptr && FT_Init_FreeType(&library) != 0) {
    library = nullptr;
    throw InputError("FreeType cannot be initialised to read the figure font.");
  }
  FT_Face ft_face = nullptr;
  if (FT_New_Face(library, FOOTHOLD_FONT_FILE, 0, &ft_face) != 0) {
    throw InputError(std::string("the figure font '") + FOOTHOLD_FONT_FILE +
                     "' cannot be read (Debian: install fonts-dejavu-core).");
  }
  face = cairo_ft_font_face_create_for_ft_face(ft_face, 0);
  return face;
}

cairo_font_options_t* FigureFontOptions() {
  static cairo_font_options_t* const options = [] {
    cairo_font_options_t* o = cairo_font_options_create();
    cairo_font_options_set_hint_style(o, CAIRO_HINT_STYLE_NONE);
    cairo_font_options_set_hint_metrics(o, CAIRO_HINT_METRICS_OFF);
    cairo_font_options_set_antialias(o, CAIRO_ANTIALIAS_GRAY);
    return o;
  }();
  return options;
}

// The font's metrics at 1 px: capital height, descent, line height.
struct UnitMetrics {
  double cap{0.0}, descent{0.0}, line{0.0};
};

UnitMetrics MeasureUnitMetrics();

const UnitMetrics& Metrics() {
  static const UnitMetrics metrics = MeasureUnitMetrics();
  return metrics;
}

// A context on a 1 x 1 surface for measuring, behind a lock.
template <typename F>
auto Measure(double size_px, F&& f) {
  static std::mutex mutex;
  static cairo_t* cr = nullptr;
  const std::lock_guard<std::mutex> lock(mutex);
  if (cr == nullptr) {
    cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1);
    cr = cairo_create(surface);
    cairo_surface_destroy(surface);
  }
  SetFigureFont(cr, size_px);
  return f(cr);
}

UnitMetrics MeasureUnitMetrics() {
  constexpr double kSize = 100.0;
  return Measure(kSize, [](cairo_t* cr) {
    cairo_text_extents_t h;
    cairo_text_extents(cr, "H", &h);
    cairo_font_extents_t f;
    cairo_font_extents(cr, &f);
    return UnitMetrics{-h.y_bearing / kSize, f.descent / kSize, f.height / kSize};
  });
}

}  // namespace

void SetFigureFont(cairo_t* cr, double size_px) {
  cairo_set_font_face(cr, FigureFontFace());
  cairo_set_font_options(cr, FigureFontOptions());
  cairo_set_font_size(cr, size_px);
}

std::string PrintableText(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (c != '\n' && (c < 0x20 || c > 0x7e)) c = '?';
  }
  return out;
}

double LineAdvance(std::string_view line, double size_px) {
  const std::string copy(line);
  return Measure(size_px, [&](cairo_t* cr) {
    cairo_text_extents_t e;
    cairo_text_extents(cr, copy.c_str(), &e);
    return e.x_advance;
  });
}

}  // namespace internal

namespace {

std::vector<std::string> Lines(std::string_view text) {
  std::vector<std::string> lines;
  const std::string printable = internal::PrintableText(text);
  std::size_t start = 0;
  while (true) {
    const std::size_t end = printable.find('\n', start);
    lines.push_back(printable.substr(start, end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return lines;
}

// Offset of the first line's baseline below the anchor, along the text's "down" [px].
double FirstBaseline(std::size_t lines, const TextStyle& style) {
  const double cap = CapHeight(style.size_px), line = LineHeight(style.size_px);
  const double block = cap + static_cast<double>(lines - 1) * line;
  switch (style.baseline) {
    case TextBaseline::kTop: return cap;
    case TextBaseline::kMiddle: return cap - block / 2.0;
    case TextBaseline::kBottom: return -static_cast<double>(lines - 1) * line;
  }
  return cap;
}

double AlignOffset(double width, TextAlign align) {
  switch (align) {
    case TextAlign::kLeft: return 0.0;
    case TextAlign::kCenter: return -width / 2.0;
    case TextAlign::kRight: return -width;
  }
  return 0.0;
}

void SetColor(cairo_t* cr, Rgb c) {
  cairo_set_source_rgb(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0);
}

void Stroke(cairo_t* cr, Rgb color, double thickness, const std::optional<Dash>& dash) {
  SetColor(cr, color);
  cairo_set_line_width(cr, thickness);
  if (dash) {
    const double pattern[2] = {dash->on, dash->off};
    cairo_set_dash(cr, pattern, 2, 0.0);
  }
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
}

void PolygonPath(cairo_t* cr, std::span<const PixelPoint> corners) {
  cairo_new_path(cr);
  for (const PixelPoint& p : corners) cairo_line_to(cr, p.x, p.y);
  cairo_close_path(cr);
}

}  // namespace

double CapHeight(double size_px) {
  return internal::Metrics().cap * size_px;
}

double LineHeight(double size_px) {
  return internal::Metrics().line * size_px;
}

double Descent(double size_px) {
  return internal::Metrics().descent * size_px;
}

int TextWidth(std::string_view text, double size_px) {
  double widest = 0.0;
  for (const std::string& line : Lines(text)) {
    widest = std::max(widest, internal::LineAdvance(line, size_px));
  }
  return static_cast<int>(std::ceil(widest - 1e-9));
}

int TextHeight(std::string_view text, double size_px) {
  const double lines = static_cast<double>(Lines(text).size());
  return static_cast<int>(std::ceil(CapHeight(size_px) + (lines - 1.0) * LineHeight(size_px)));
}

PixelRect TextBounds(double x, double y, std::string_view text, const TextStyle& style) {
  const std::vector<std::string> lines = Lines(text);
  const double width = TextWidth(text, style.size_px);
  if (width <= 0.0) return {};
  const double halo = style.halo ? 1.5 : 0.0;
  // In the text's own frame (x along it, y down across it), relative to the anchor.
  const double top = FirstBaseline(lines.size(), style) - CapHeight(style.size_px) - halo;
  const double bottom = FirstBaseline(lines.size(), style) +
                        static_cast<double>(lines.size() - 1) * LineHeight(style.size_px) +
                        Descent(style.size_px) + halo;
  const double left = AlignOffset(width, style.align) - halo;
  const double right = left + width + 2.0 * halo;
  // Vertical text: the frame's x goes up the screen, its y to the right.
  const double x0 = style.vertical ? x + top : x + left;
  const double x1 = style.vertical ? x + bottom : x + right;
  const double y0 = style.vertical ? y - right : y + top;
  const double y1 = style.vertical ? y - left : y + bottom;
  // Pixel i spans [i - 0.5, i + 0.5).
  const int px0 = static_cast<int>(std::floor(x0 + 0.5)),
            px1 = static_cast<int>(std::ceil(x1 - 0.5));
  const int py0 = static_cast<int>(std::floor(y0 + 0.5)),
            py1 = static_cast<int>(std::ceil(y1 - 0.5));
  return {px0, py0, px1 - px0 + 1, py1 - py0 + 1};
}

Canvas::Canvas(int width, int height, Rgb background)
    : ops_(std::make_shared<std::vector<DrawOp>>()), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > kMaxPngSide || height > kMaxPngSide) {
    std::ostringstream msg;
    msg << "figure size " << width << " x " << height << " is not within 1 .. " << kMaxPngSide
        << " pixels per side.";
    throw InputError(msg.str());
  }
  Record([](cairo_t* cr) {
    // Pixel (i, j) is centred on the point (i, j) (image.h).
    cairo_translate(cr, 0.5, 0.5);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  });
  FillRect({0, 0, width, height}, background);
}

void Canvas::Record(DrawOp op) {
  FOOTHOLD_CHECK(ops_ != nullptr, "drawing on a finished canvas");
  ops_->push_back(std::move(op));
}

void Canvas::FillRect(const PixelRect& rect, Rgb color) {
  if (rect.empty()) return;
  FillBox({rect.x - 0.5, rect.y - 0.5, rect.x + rect.width - 0.5, rect.y + rect.height - 0.5},
          color);
}

void Canvas::FillBox(const PixelBox& box, Rgb color) {
  Record([box, color](cairo_t* cr) {
    cairo_rectangle(cr, box.x0, box.y0, box.x1 - box.x0, box.y1 - box.y0);
    SetColor(cr, color);
    cairo_fill(cr);
  });
}

void Canvas::DrawRect(const PixelRect& rect, Rgb color, int thickness) {
  if (rect.empty() || thickness <= 0) return;
  const double t = std::min({thickness, rect.width, rect.height}) * 1.0;
  Record([rect, color, t](cairo_t* cr) {
    cairo_rectangle(cr, rect.x - 0.5 + t / 2.0, rect.y - 0.5 + t / 2.0, rect.width - t,
                    rect.height - t);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
    Stroke(cr, color, t, std::nullopt);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  });
}

void Canvas::DrawLine(PixelPoint a, PixelPoint b, Rgb color, double thickness,
                      std::optional<Dash> dash) {
  DrawPolyline({a, b}, color, thickness, dash);
}

void Canvas::DrawPolyline(const std::vector<PixelPoint>& points, Rgb color, double thickness,
                          std::optional<Dash> dash) {
  Record([points, color, thickness, dash](cairo_t* cr) {
    cairo_new_path(cr);
    bool open = false;
    for (const PixelPoint& p : points) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
        open = false;
        continue;
      }
      if (open) {
        cairo_line_to(cr, p.x, p.y);
      } else {
        cairo_move_to(cr, p.x, p.y);
        open = true;
      }
    }
    Stroke(cr, color, thickness, dash);
  });
}

void Canvas::DrawCircle(PixelPoint center, double radius, Rgb color, double thickness) {
  Record([=](cairo_t* cr) {
    cairo_new_path(cr);
    cairo_arc(cr, center.x, center.y, std::max(radius, 0.0), 0.0, 2.0 * std::numbers::pi);
    Stroke(cr, color, thickness, std::nullopt);
  });
}

void Canvas::FillCircle(PixelPoint center, double radius, Rgb color) {
  Record([=](cairo_t* cr) {
    cairo_new_path(cr);
    cairo_arc(cr, center.x, center.y, std::max(radius, 0.0), 0.0, 2.0 * std::numbers::pi);
    SetColor(cr, color);
    cairo_fill(cr);
  });
}

void Canvas::DrawArrow(PixelPoint from, PixelPoint to, Rgb color, double thickness,
                       double head_length) {
  const double dx = to.x - from.x, dy = to.y - from.y;
  const double length = std::hypot(dx, dy);
  if (!(length > 0.0)) return;
  const double ux = dx / length, uy = dy / length;
  const double head = std::min(head_length, length);
  const PixelPoint base{to.x - ux * head, to.y - uy * head};
  Record([](cairo_t* cr) { cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT); });
  DrawLine(from, base, color, thickness);
  Record([](cairo_t* cr) { cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND); });
  const double half = std::max(head * 0.45, thickness);
  const std::array<PixelPoint, 3> tip{to, PixelPoint{base.x - uy * half, base.y + ux * half},
                                      PixelPoint{base.x + uy * half, base.y - ux * half}};
  FillPolygon(tip, color);
}

void Canvas::DrawPolygon(std::span<const PixelPoint> corners, Rgb color, double thickness) {
  if (corners.size() < 2) return;
  Record([points = std::vector<PixelPoint>(corners.begin(), corners.end()), color,
          thickness](cairo_t* cr) {
    PolygonPath(cr, points);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
    Stroke(cr, color, thickness, std::nullopt);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  });
}

void Canvas::FillPolygon(std::span<const PixelPoint> corners, Rgb color) {
  if (corners.size() < 3) return;
  Record([points = std::vector<PixelPoint>(corners.begin(), corners.end()), color](cairo_t* cr) {
    PolygonPath(cr, points);
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
    SetColor(cr, color);
    cairo_fill(cr);
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
  });
}

void Canvas::Hatch(std::span<const PixelBox> boxes, Rgb color) {
  if (boxes.empty()) return;
  Record([boxes = std::vector<PixelBox>(boxes.begin(), boxes.end()), color](cairo_t* cr) {
    constexpr double kPeriod = 6.0;  // Stripe spacing along x [px]: dense enough for a 2 cm cell.
    constexpr double kWidth = 2.0;   // Stripe width across the stripe [px].
    cairo_save(cr);
    cairo_new_path(cr);
    PixelBox all = boxes.front();
    for (const PixelBox& b : boxes) {
      cairo_rectangle(cr, b.x0, b.y0, b.x1 - b.x0, b.y1 - b.y0);
      all = {std::min(all.x0, b.x0), std::min(all.y0, b.y0), std::max(all.x1, b.x1),
             std::max(all.y1, b.y1)};
    }
    cairo_clip(cr);
    // Stripes x + y = c, centred on c = 6 k + 0.5 (aligned to the canvas, not to the boxes).
    const double first = std::floor((all.x0 + all.y0) / kPeriod) * kPeriod + 0.5;
    cairo_new_path(cr);
    for (double c = first; c <= all.x1 + all.y1 + kPeriod; c += kPeriod) {
      cairo_move_to(cr, c - (all.y0 - 1.0), all.y0 - 1.0);
      cairo_line_to(cr, c - (all.y1 + 1.0), all.y1 + 1.0);
    }
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    Stroke(cr, color, kWidth, std::nullopt);
    cairo_restore(cr);
  });
}

void Canvas::DrawRaster(const Image& raster, const PixelBox& area) {
  if (raster.width() <= 0 || raster.height() <= 0) return;
  Record([raster, area](cairo_t* cr) {
    cairo_surface_t* pixels =
        cairo_image_surface_create(CAIRO_FORMAT_RGB24, raster.width(), raster.height());
    cairo_surface_flush(pixels);
    unsigned char* data = cairo_image_surface_get_data(pixels);
    const int stride = cairo_image_surface_get_stride(pixels);
    for (int y = 0; y < raster.height(); ++y) {
      auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
      for (int x = 0; x < raster.width(); ++x) {
        const Rgb p = raster.pixel(x, y);
        row[x] = (std::uint32_t{p.r} << 16) | (std::uint32_t{p.g} << 8) | std::uint32_t{p.b};
      }
    }
    cairo_surface_mark_dirty(pixels);
    cairo_save(cr);
    cairo_translate(cr, area.x0, area.y0);
    cairo_scale(cr, (area.x1 - area.x0) / raster.width(), (area.y1 - area.y0) / raster.height());
    cairo_set_source_surface(cr, pixels, 0.0, 0.0);
    cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
    cairo_rectangle(cr, 0.0, 0.0, raster.width(), raster.height());
    cairo_fill(cr);
    cairo_restore(cr);
    cairo_surface_destroy(pixels);
  });
}

void Canvas::DrawText(double x, double y, std::string_view text, Rgb color,
                      const TextStyle& style) {
  const std::vector<std::string> lines = Lines(text);
  const double first = FirstBaseline(lines.size(), style);
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (lines[k].empty()) continue;
    const double left = AlignOffset(internal::LineAdvance(lines[k], style.size_px), style.align);
    const double baseline = first + static_cast<double>(k) * LineHeight(style.size_px);
    // Where the line starts in the figure's pixels (+0.5: the pixel convention); vertical text
    // is turned 90 degrees counter-clockwise about the anchor.
    const double dx = style.vertical ? x + baseline : x + left;
    const double dy = style.vertical ? y - left : y + baseline;
    texts_.push_back({lines[k], dx + 0.5, dy + 0.5, style.size_px, style.vertical});
    Record([line = lines[k], x, y, left, baseline, color, style](cairo_t* cr) {
      cairo_save(cr);
      internal::SetFigureFont(cr, style.size_px);
      cairo_translate(cr, x, y);
      if (style.vertical) cairo_rotate(cr, -std::numbers::pi / 2.0);
      cairo_move_to(cr, left, baseline);
      if (style.halo) {
        cairo_text_path(cr, line.c_str());
        SetColor(cr, *style.halo);
        cairo_set_line_width(cr, 3.0);
        cairo_stroke_preserve(cr);
        SetColor(cr, color);
        cairo_fill(cr);
      } else {
        SetColor(cr, color);
        cairo_show_text(cr, line.c_str());
      }
      cairo_restore(cr);
    });
  }
}

void Canvas::PushClip(const PixelRect& rect) {
  Record([rect](cairo_t* cr) {
    cairo_save(cr);
    cairo_new_path(cr);
    cairo_rectangle(cr, rect.x - 0.5, rect.y - 0.5, rect.width, rect.height);
    cairo_clip(cr);
  });
}

void Canvas::PopClip() {
  Record([](cairo_t* cr) { cairo_restore(cr); });
}

Figure Canvas::Finish() {
  FOOTHOLD_CHECK(ops_ != nullptr, "a canvas finished twice");
  Figure figure;
  figure.ops_ = std::move(ops_);
  figure.width_ = width_;
  figure.height_ = height_;
  figure.texts_ = std::move(texts_);
  return figure;
}

}  // namespace foothold
