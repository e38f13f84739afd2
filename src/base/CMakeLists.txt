# The bottom layer: errors and checks, geometry and angles, legs, formatting and parsing, JSON,
# files, progress and the seeded random source. Needs Eigen and nlohmann-json only.
foothold_add_library(base
  SOURCES leg.cc error.cc file_util.cc parse.cc format.cc json_parse.cc progress.cc
          option_check.cc statistics.cc shipped_data.cc
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json)
# Where the shipped data is found at run time (shipped_data.h): the build tree (whose programs use
# the source tree's data), the data folder's name below a prefix, and the configured prefix's.
target_compile_definitions(foothold_base PRIVATE
  FOOTHOLD_BUILD_DIR="${PROJECT_BINARY_DIR}"
  FOOTHOLD_INSTALL_DATADIR="${CMAKE_INSTALL_DATADIR}"
  FOOTHOLD_CONFIGURED_SHARE_DIR="${CMAKE_INSTALL_FULL_DATADIR}/foothold")
target_link_libraries(foothold_base PRIVATE ${CMAKE_DL_LIBS})  # dladdr1
foothold_add_test(base_test SOURCES test/core_test.cc test/json_parse_test.cc test/progress_test.cc
  test/random_test.cc test/enum_names_test.cc test/statistics_test.cc test/shipped_data_test.cc
  DEPS foothold::base)
