foothold_add_library(core
  SOURCES leg.cc error.cc point_cloud.cc file_util.cc parse.cc format.cc
  DEPS Eigen3::Eigen)
foothold_add_test(core_test SOURCES test/core_test.cc DEPS foothold::core)
