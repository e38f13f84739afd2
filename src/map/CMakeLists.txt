foothold_add_library(map
  SOURCES elevation_map.cc elevation_image.cc hole_filling.cc map_io.cc frame_registration.cc
  DEPS foothold::core)
# map_test links io, terrain, features and report (tests only: the library itself needs only
# core): clouds to map, the PNG reader for elevation images, features on an image's map.
foothold_add_test(map_test
  SOURCES test/map_test.cc test/map_cli_test.cc test/elevation_image_test.cc
          test/hole_filling_test.cc test/frame_registration_target_test.cc
  DEPS foothold::map foothold::io foothold::terrain foothold::features foothold::report
       nlohmann_json::nlohmann_json)
