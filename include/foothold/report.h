#pragma once
/// @file
/// Every header of foothold::report: figures and the HTML report.
/// Link foothold::report (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/report/bar_chart.h"         // IWYU pragma: export
#include "foothold/report/color_map.h"         // IWYU pragma: export
#include "foothold/report/elevation_figure.h"  // IWYU pragma: export
#include "foothold/report/html_report.h"       // IWYU pragma: export
#include "foothold/report/image.h"             // IWYU pragma: export
#include "foothold/report/layer_export.h"      // IWYU pragma: export
#include "foothold/report/line_plot.h"         // IWYU pragma: export
#include "foothold/report/plot_axes.h"         // IWYU pragma: export
