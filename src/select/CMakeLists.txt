foothold_add_library(select
  SOURCES foothold_selector.cc leg_check.cc checked_selection.cc map_layers.cc
    leg_features.cc
  DEPS foothold::features foothold::cost foothold::robot foothold::map)
foothold_add_test(select_test SOURCES test/foothold_selector_test.cc test/leg_check_test.cc
  test/leg_features_test.cc test/map_layers_test.cc test/terrain_exclusions_test.cc
  DEPS foothold::select foothold::terrain foothold::io)
foothold_add_test(select_cli_test SOURCES test/select_cli_test.cc
  DEPS foothold::map foothold::cost foothold::terrain nlohmann_json::nlohmann_json)
