#pragma once
/// @file
/// A self-contained HTML report (one index.html with inline CSS) built from sections of
/// headings, paragraphs, preformatted text, tables, figures drawn inline as SVG and images
/// referenced by relative file name.

#include <string>
#include <string_view>
#include <vector>

#include "foothold/output/canvas.h"

namespace foothold {

/// Escapes text for HTML element content and attribute values: & < > " '.
std::string HtmlEscape(std::string_view text);

/// Collects the report's blocks in order and writes them as one HTML page. All text is escaped;
/// nothing the caller passes is interpreted as HTML.
class HtmlReport {
 public:
  /// A report whose page title and top heading is `title`.
  explicit HtmlReport(std::string title);

  /// Starts a new section with heading `title` (an <h2>); later blocks belong to it.
  void AddSection(std::string title);
  /// A paragraph of plain text.
  void AddParagraph(std::string text);
  /// A paragraph of plain text ended by a link to `href` reading `link_text`, e.g. to a
  /// document that explains it. Throws InputError when `href` is empty, absolute or a URL (the
  /// page loads nothing from the network); ".." may climb out of the report's folder.
  void AddLinkedParagraph(std::string text, std::string link_text, std::string href);
  /// Preformatted text (monospace, whitespace kept), e.g. an aligned text table.
  void AddPreformatted(std::string text);
  /// A table with a header row; throws InputError when a row's length differs from the header's.
  void AddTable(std::vector<std::string> header, std::vector<std::vector<std::string>> rows);
  /// An image by file name relative to the report's folder (e.g. "map.png") with a caption.
  /// Throws InputError when `relative_path` is empty, absolute, a URL or leaves the folder
  /// ("..").
  void AddImage(std::string relative_path, std::string caption);
  /// `figure` drawn inline as SVG (Figure::ToSvg: crisp at any zoom, its text searchable) with
  /// `caption`, ended by a link to `png_file`, the same figure as a PNG file beside the page
  /// (relative as for AddImage; empty = no link).
  void AddFigure(const Figure& figure, std::string png_file, std::string caption);

  /// The whole page.
  std::string ToHtml() const;
  /// Writes ToHtml() to `path` atomically; throws InputError naming `path` on failure.
  void Write(const std::string& path) const;

  /// Number of blocks added so far (sections included).
  std::size_t block_count() const { return blocks_.size(); }

 private:
  enum class Kind {
    kSection,
    kParagraph,
    kLinkedParagraph,
    kPreformatted,
    kTable,
    kImage,
    kFigure
  };
  struct Block {
    Kind kind;
    std::string text{};                            // heading, paragraph, pre, image caption
    std::string path{};                            // image, figure's PNG
    std::vector<std::string> header{};             // table
    std::vector<std::vector<std::string>> rows{};  // table
    std::string link_text{};                       // linked paragraph (its href in `path`)
    std::string svg{};                             // figure
  };
  std::string title_;
  std::vector<Block> blocks_;
  int figures_{0};
};

}  // namespace foothold
