# The bottom layer: errors and checks, geometry and angles, legs, formatting and parsing, JSON,
# files, progress and the seeded random source. Needs Eigen and nlohmann-json only.
foothold_add_library(base
  SOURCES leg.cc error.cc file_util.cc parse.cc format.cc json_parse.cc progress.cc
          option_check.cc statistics.cc
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json)
foothold_add_test(base_test SOURCES test/core_test.cc test/json_parse_test.cc test/progress_test.cc
  test/random_test.cc test/enum_names_test.cc test/statistics_test.cc
  DEPS foothold::base)
