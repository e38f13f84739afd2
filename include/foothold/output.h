#pragma once
/// @file
/// Every header of foothold::output: figures (a small drawing library), the HTML report, the
/// export of map layers and a selection as JSON, text and figure.
/// Link foothold::output (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/output/bar_chart.h"
#include "foothold/output/canvas.h"            // IWYU pragma: export
#include "foothold/output/color_map.h"         // IWYU pragma: export
#include "foothold/output/elevation_figure.h"  // IWYU pragma: export
#include "foothold/output/html_report.h"       // IWYU pragma: export
#include "foothold/output/image.h"             // IWYU pragma: export
#include "foothold/output/layer_export.h"      // IWYU pragma: export
#include "foothold/output/line_plot.h"         // IWYU pragma: export
#include "foothold/output/plot_axes.h"         // IWYU pragma: export
#include "foothold/output/selection_output.h"  // IWYU pragma: export
