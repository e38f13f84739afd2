foothold_add_library(walk
  SOURCES gait.cc walk_map.cc foothold_strategy.cc failure.cc trial.cc experiment.cc json_fields.cc
          walk_files.cc walk_figures.cc localisation.cc robot_figures.cc
  DEPS foothold::sim foothold::select foothold::features foothold::map foothold::cost
       foothold::robot foothold::terrain foothold::report
  PRIVATE_DEPS mujoco::mujoco Threads::Threads)
foothold_add_test(walk_test
  SOURCES test/walk_test.cc test/localisation_test.cc
  DEPS foothold::walk)
foothold_add_test(walk_cli_test
  SOURCES test/walk_cli_test.cc
  DEPS nlohmann_json::nlohmann_json)
foothold_add_test(walk_shard_cli_test
  SOURCES test/walk_shard_cli_test.cc
  DEPS nlohmann_json::nlohmann_json)
foothold_add_test(walk_files_test
  SOURCES test/walk_files_test.cc
  DEPS foothold::walk)
foothold_add_test(robot_figures_test
  SOURCES test/robot_figures_test.cc
  DEPS foothold::walk)
