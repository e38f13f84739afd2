foothold_add_library(core
  SOURCES leg.cc error.cc point_cloud.cc file_util.cc parse.cc format.cc json_parse.cc progress.cc
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json)
foothold_add_test(core_test SOURCES test/core_test.cc test/json_parse_test.cc test/progress_test.cc
  DEPS foothold::core)
