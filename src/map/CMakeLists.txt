foothold_add_library(map
  SOURCES elevation_map.cc elevation_image.cc map_io.cc
  DEPS foothold::core)
# map_test links io and terrain (tests only: the library itself needs only core).
foothold_add_test(map_test
  SOURCES test/map_test.cc test/map_cli_test.cc
  DEPS foothold::map foothold::io foothold::terrain nlohmann_json::nlohmann_json)
