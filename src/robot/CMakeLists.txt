foothold_add_library(robot
  SOURCES robot_model.cc kinematics.cc default_footholds.cc
  DEPS foothold::core Eigen3::Eigen nlohmann_json::nlohmann_json yaml-cpp)
foothold_add_test(robot_test
  SOURCES test/robot_model_test.cc test/kinematics_test.cc test/default_footholds_test.cc
  DEPS foothold::robot)
foothold_add_test(robot_cli_test
  SOURCES test/cli_test.cc
  DEPS foothold::robot nlohmann_json::nlohmann_json)
