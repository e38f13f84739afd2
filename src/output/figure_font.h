#pragma once
/// @file
/// Private: the one font of every figure (DejaVu Sans read from FOOTHOLD_FONT_FILE through
/// FreeType, unhinted) set on a cairo context, and text measured with it.

#include <cairo.h>

#include <string>
#include <string_view>

namespace foothold::internal {

/// Sets the figure font at `size_px` on `cr`: the face from the TrueType file, no hinting of
/// outlines or metrics (positions scale linearly with the size, so a layout measured once is the
/// one drawn), grey anti-aliasing. InputError naming the file when it cannot be read.
void SetFigureFont(cairo_t* cr, double size_px);

/// `text` with every byte outside printable ASCII replaced by '?' (what DrawText draws).
std::string PrintableText(std::string_view text);

/// Advance width of one line of printable text at `size_px` [px].
double LineAdvance(std::string_view line, double size_px);

}  // namespace foothold::internal
