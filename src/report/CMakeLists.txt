foothold_add_library(report
  SOURCES
    bar_chart.cc
    color_map.cc
    elevation_figure.cc
    html_report.cc
    image.cc
    layer_export.cc
    line_plot.cc
    plot_axes.cc
    stb_bridge.cc
  DEPS foothold::map)
# The stb headers live in /usr/include/stb and are included as <stb/...>; their code is built
# without the project's warning flags in the one file that defines their implementation.
set_source_files_properties(stb_bridge.cc PROPERTIES COMPILE_OPTIONS "-w")

foothold_add_test(report_test
  SOURCES test/report_test.cc test/raster_test.cc
  DEPS foothold::report)

# `foothold view` and the `select --png` figure, run through the built program.
if(TARGET foothold::terrain)
  foothold_add_test(figure_cli_test
    SOURCES test/figure_cli_test.cc test/export_cli_test.cc
    DEPS foothold::report foothold::map foothold::terrain nlohmann_json::nlohmann_json)
endif()
