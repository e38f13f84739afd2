#include "foothold/output/html_report.h"

#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"

namespace foothold {

std::string HtmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

HtmlReport::HtmlReport(std::string title) : title_(std::move(title)) {}

void HtmlReport::AddSection(std::string title) {
  blocks_.push_back({Kind::kSection, std::move(title), {}, {}, {}, {}, {}});
}

void HtmlReport::AddParagraph(std::string text) {
  blocks_.push_back({Kind::kParagraph, std::move(text), {}, {}, {}, {}, {}});
}

void HtmlReport::AddLinkedParagraph(std::string text, std::string link_text, std::string href) {
  const bool absolute = !href.empty() && (href[0] == '/' || href[0] == '\\');
  if (href.empty() || absolute || href.find(':') != std::string::npos) {
    throw InputError("report link '" + href + "' is not a path relative to the report's folder.");
  }
  blocks_.push_back(
      {Kind::kLinkedParagraph, std::move(text), std::move(href), {}, {}, std::move(link_text), {}});
}

void HtmlReport::AddPreformatted(std::string text) {
  blocks_.push_back({Kind::kPreformatted, std::move(text), {}, {}, {}, {}, {}});
}

void HtmlReport::AddTable(std::vector<std::string> header,
                          std::vector<std::vector<std::string>> rows) {
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].size() != header.size()) {
      std::ostringstream msg;
      msg << "report table row " << r << " has " << rows[r].size() << " cells but the header has "
          << header.size() << ".";
      throw InputError(msg.str());
    }
  }
  blocks_.push_back({Kind::kTable, {}, {}, std::move(header), std::move(rows), {}, {}});
}

namespace {

// InputError unless `path` is a file name relative to the report's folder: not empty, not
// absolute, not a URL, no "..".
void RequireRelativeFile(const std::string& path) {
  const bool absolute = !path.empty() && (path[0] == '/' || path[0] == '\\');
  const bool url = path.find(':') != std::string::npos;
  bool parent = false;
  std::size_t start = 0;
  while (start <= path.size()) {
    std::size_t end = path.find_first_of("/\\", start);
    if (end == std::string::npos) end = path.size();
    if (path.compare(start, end - start, "..") == 0) parent = true;
    start = end + 1;
  }
  if (path.empty() || absolute || url || parent) {
    throw InputError("report image path '" + path +
                     "' is not a file name relative to the report's folder.");
  }
}

}  // namespace

void HtmlReport::AddImage(std::string relative_path, std::string caption) {
  RequireRelativeFile(relative_path);
  blocks_.push_back({Kind::kImage, std::move(caption), std::move(relative_path), {}, {}, {}, {}});
}

void HtmlReport::AddFigure(const Figure& figure, std::string png_file, std::string caption) {
  if (!png_file.empty()) RequireRelativeFile(png_file);
  std::string svg = figure.ToSvg("fig" + std::to_string(++figures_));
  svg.insert(4, " role=\"img\" aria-label=\"" + HtmlEscape(caption) + "\"");
  blocks_.push_back(
      {Kind::kFigure, std::move(caption), std::move(png_file), {}, {}, {}, std::move(svg)});
}

namespace {

constexpr std::string_view kCss = R"css(
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; margin: 2em auto;
       max-width: 1100px; padding: 0 1em; color: #222; line-height: 1.45; }
h1 { font-size: 1.7em; border-bottom: 2px solid #ccc; padding-bottom: .2em; }
h2 { font-size: 1.3em; margin-top: 1.8em; border-bottom: 1px solid #e3e3e3; }
pre { background: #f6f8fa; border: 1px solid #e1e4e8; padding: .8em; overflow-x: auto;
      font-size: .9em; }
table { border-collapse: collapse; margin: 1em 0; font-size: .95em; }
th, td { border: 1px solid #d0d7de; padding: .3em .7em; text-align: right; }
th { background: #f0f3f6; }
td:first-child, th:first-child { text-align: left; }
figure { margin: 1.2em 0; }
figure img, figure svg { max-width: 100%; height: auto; border: 1px solid #e1e4e8; }
figcaption { color: #555; font-size: .9em; margin-top: .3em; }
)css";

}  // namespace

std::string HtmlReport::ToHtml() const {
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<title>" << HtmlEscape(title_) << "</title>\n<style>" << kCss << "</style>\n"
      << "</head>\n<body>\n<h1>" << HtmlEscape(title_) << "</h1>\n";
  bool in_section = false;
  for (const Block& b : blocks_) {
    switch (b.kind) {
      case Kind::kSection:
        if (in_section) out << "</section>\n";
        out << "<section>\n<h2>" << HtmlEscape(b.text) << "</h2>\n";
        in_section = true;
        break;
      case Kind::kParagraph: out << "<p>" << HtmlEscape(b.text) << "</p>\n"; break;
      case Kind::kLinkedParagraph:
        out << "<p>" << HtmlEscape(b.text) << " <a href=\"" << HtmlEscape(b.path) << "\">"
            << HtmlEscape(b.link_text) << "</a></p>\n";
        break;
      case Kind::kPreformatted: out << "<pre>" << HtmlEscape(b.text) << "</pre>\n"; break;
      case Kind::kTable:
        out << "<table>\n<thead><tr>";
        for (const std::string& h : b.header) out << "<th>" << HtmlEscape(h) << "</th>";
        out << "</tr></thead>\n<tbody>\n";
        for (const auto& row : b.rows) {
          out << "<tr>";
          for (const std::string& cell : row) out << "<td>" << HtmlEscape(cell) << "</td>";
          out << "</tr>\n";
        }
        out << "</tbody>\n</table>\n";
        break;
      case Kind::kImage:
        out << "<figure>\n<img src=\"" << HtmlEscape(b.path) << "\" alt=\"" << HtmlEscape(b.text)
            << "\">\n";
        if (!b.text.empty()) out << "<figcaption>" << HtmlEscape(b.text) << "</figcaption>\n";
        out << "</figure>\n";
        break;
      case Kind::kFigure:
        out << "<figure>\n" << b.svg << "<figcaption>" << HtmlEscape(b.text);
        if (!b.path.empty()) {
          out << (b.text.empty() ? "" : " ") << "(<a href=\"" << HtmlEscape(b.path)
              << "\">PNG</a>)";
        }
        out << "</figcaption>\n</figure>\n";
        break;
    }
  }
  if (in_section) out << "</section>\n";
  out << "</body>\n</html>\n";
  return out.str();
}

void HtmlReport::Write(const std::string& path) const {
  const std::string html = ToHtml();
  WriteFileAtomically(
      path,
      [&](std::ostream& os) { os.write(html.data(), static_cast<std::streamsize>(html.size())); },
      true);
}

}  // namespace foothold
