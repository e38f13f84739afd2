# The PNG reader (png_reader.cc) decodes with libpng and checks chunk CRCs with zlib.
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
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
    png_reader.cc
    stb_bridge.cc
  DEPS foothold::map
  PRIVATE_DEPS PNG::PNG ZLIB::ZLIB)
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
