# What the program draws and writes for people: figures (a small drawing library on stb), the HTML
# report, the export of map layers and a selection as JSON, text and figure.
foothold_add_library(output
  SOURCES
    bar_chart.cc
    color_map.cc
    elevation_figure.cc
    html_report.cc
    image.cc
    layer_export.cc
    line_plot.cc
    plot_axes.cc
    selection_output.cc
    stb_bridge.cc
  DEPS foothold::planning)
# The stb headers live in /usr/include/stb and are included as <stb/...>; their code is built
# without the project's warning flags in the one file that defines their implementation.
set_source_files_properties(stb_bridge.cc PROPERTIES COMPILE_OPTIONS "-w")
foothold_add_test(output_test
  SOURCES test/report_test.cc test/raster_test.cc
  DEPS foothold::output)
