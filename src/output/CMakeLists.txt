# What the program draws and writes for people: figures (drawn with Cairo, docs/REPORT.md), the
# HTML report, the export of map layers and a selection as JSON, text and figure.
# Cairo by its pkg-config module cairo-ft (Cairo with its FreeType font backend, which pulls in
# cairo and freetype2); its SVG and PNG surfaces are part of Debian's libcairo2.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo-ft>=1.16 cairo-svg)
# The figures' one font, read from its file so that figures do not depend on fontconfig's setup
# (docs/REPORT.md, "How figures are drawn"). Debian: fonts-dejavu-core.
find_file(FOOTHOLD_FONT_FILE DejaVuSans.ttf
  PATHS /usr/share/fonts/truetype/dejavu /usr/share/fonts/TTF /usr/share/fonts/dejavu
        /usr/share/fonts/truetype /usr/local/share/fonts
  NO_DEFAULT_PATH)
if(NOT FOOTHOLD_FONT_FILE)
  message(FATAL_ERROR "DejaVuSans.ttf not found (Debian: apt-get install fonts-dejavu-core; or "
                      "-DFOOTHOLD_FONT_FILE=/path/to/DejaVuSans.ttf)")
endif()
foothold_add_library(output
  SOURCES
    bar_chart.cc
    canvas.cc
    color_map.cc
    elevation_figure.cc
    figure.cc
    html_report.cc
    image.cc
    layer_export.cc
    line_plot.cc
    plot_axes.cc
    selection_output.cc
    stb_bridge.cc
  DEPS foothold::planning
  PRIVATE_DEPS PkgConfig::CAIRO)
set_source_files_properties(canvas.cc PROPERTIES
  COMPILE_DEFINITIONS "FOOTHOLD_FONT_FILE=\"${FOOTHOLD_FONT_FILE}\"")
# The stb headers live in /usr/include/stb and are included as <stb/...>; their code is built
# without the project's warning flags in the one file that defines their implementation.
set_source_files_properties(stb_bridge.cc PROPERTIES COMPILE_OPTIONS "-w")
foothold_add_test(output_test
  SOURCES test/report_test.cc test/raster_test.cc test/figure_test.cc
  DEPS foothold::output)
