// The outputs of a Figure: its operations replayed onto a raster (PNG) or into Cairo's SVG
// surface, whose document is then made fit for a page.
#include <cairo-svg.h>
#include <cairo.h>

#include <map>
#include <ostream>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/output/canvas.h"
#include "foothold/output/html_report.h"

namespace foothold {

namespace {

cairo_status_t AppendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

// Draws `ops` onto `target`, then flushes it (an image surface: its pixels stay) or finishes
// it (an SVG surface: the document is written), and checks that both went well.
void Replay(const std::vector<DrawOp>& ops, cairo_surface_t* target, bool finish,
            const char* what) {
  cairo_t* cr = cairo_create(target);
  for (const DrawOp& op : ops) op(cr);
  const cairo_status_t status = cairo_status(cr);
  cairo_destroy(cr);
  if (finish) {
    cairo_surface_finish(target);
  } else {
    cairo_surface_flush(target);
  }
  const cairo_status_t surface_status = cairo_surface_status(target);
  FOOTHOLD_CHECK(
      status == CAIRO_STATUS_SUCCESS && surface_status == CAIRO_STATUS_SUCCESS,
      what << " of a figure failed: "
           << cairo_status_to_string(status != CAIRO_STATUS_SUCCESS ? status : surface_status));
}

// The ids of Cairo's SVG (glyphs, clips, images, surfaces) renamed prefix-1, prefix-2, ... in
// the order they are defined, with every reference to them (href="#id", url(#id)): Cairo numbers
// images and surfaces by a counter of the whole process, and ids must be unique in a page.
std::string RenumberIds(const std::string& svg, std::string_view prefix) {
  std::map<std::string, std::string, std::less<>> renamed;
  for (std::size_t at = svg.find(" id=\""); at != std::string::npos;
       at = svg.find(" id=\"", at + 1)) {
    const std::size_t start = at + 5, end = svg.find('"', start);
    renamed.emplace(svg.substr(start, end - start),
                    std::string(prefix) + "-" + std::to_string(renamed.size() + 1));
  }
  std::string out;
  out.reserve(svg.size());
  std::size_t copied = 0;
  for (std::size_t at = 0; at < svg.size(); ++at) {
    std::size_t start = std::string::npos;
    for (const std::string_view marker : {" id=\"", "href=\"#", "url(#"}) {
      if (svg.compare(at, marker.size(), marker) == 0) start = at + marker.size();
    }
    if (start == std::string::npos) continue;
    const std::size_t end = svg.find_first_of("\")", start);
    const auto it = renamed.find(std::string_view(svg).substr(start, end - start));
    if (end == std::string::npos || it == renamed.end()) continue;
    out.append(svg, copied, start - copied);
    out += it->second;
    copied = end;
    at = end;
  }
  out.append(svg, copied);
  return out;
}

// The text layer: every line of text as a transparent <text> at its place and size.
std::string TextLayer(const std::vector<FigureText>& texts) {
  std::ostringstream layer;
  layer << "<g font-family=\"DejaVu Sans\" fill=\"#000\" fill-opacity=\"0\">\n";
  for (const FigureText& t : texts) {
    layer << "<text x=\"" << t.x << "\" y=\"" << t.y << "\" font-size=\"" << t.size_px << "\"";
    if (t.vertical) layer << " transform=\"rotate(-90 " << t.x << " " << t.y << ")\"";
    layer << ">" << HtmlEscape(t.text) << "</text>\n";
  }
  layer << "</g>\n";
  return layer.str();
}

void ReplaceAll(std::string& s, std::string_view from, std::string_view to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) {
    s.replace(at, from.size(), to);
  }
}

}  // namespace

bool Figure::HasText(std::string_view text) const {
  for (const FigureText& t : texts_) {
    if (t.text == text) return true;
  }
  return false;
}

Image Figure::Rasterize() const {
  FOOTHOLD_CHECK(ops_ != nullptr, "rasterising an empty figure");
  cairo_surface_t* target = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width_, height_);
  Replay(*ops_, target, false, "rasterising");
  Image image(width_, height_);
  const unsigned char* data = cairo_image_surface_get_data(target);
  const int stride = cairo_image_surface_get_stride(target);
  for (int y = 0; y < height_; ++y) {
    const auto* row =
        reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < width_; ++x) {
      const std::uint32_t p = row[x];
      image.SetPixel(x, y,
                     {static_cast<std::uint8_t>(p >> 16), static_cast<std::uint8_t>(p >> 8),
                      static_cast<std::uint8_t>(p)});
    }
  }
  cairo_surface_destroy(target);
  return image;
}

std::string Figure::EncodePng() const {
  return Rasterize().EncodePng();
}

void Figure::SavePng(const std::string& path) const {
  Rasterize().SavePng(path);
}

std::string Figure::ToSvg(std::string_view id_prefix) const {
  FOOTHOLD_CHECK(ops_ != nullptr, "writing an empty figure as SVG");
  std::string svg;
  cairo_surface_t* target =
      cairo_svg_surface_create_for_stream(&AppendToString, &svg, width_, height_);
  cairo_svg_surface_set_document_unit(target, CAIRO_SVG_UNIT_PX);
  Replay(*ops_, target, true, "writing SVG");
  cairo_surface_destroy(target);
  const std::size_t start = svg.find("<svg");
  FOOTHOLD_CHECK(start != std::string::npos, "Cairo's SVG has no <svg> element");
  svg = RenumberIds(svg.substr(start), id_prefix);
  ReplaceAll(svg, "<image ", "<image style=\"image-rendering:pixelated\" ");
  const std::size_t end = svg.rfind("</svg>");
  FOOTHOLD_CHECK(end != std::string::npos, "Cairo's SVG has no </svg>");
  svg.insert(end, TextLayer(texts_));
  return svg;
}

}  // namespace foothold
