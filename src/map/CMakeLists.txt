foothold_add_library(map
  SOURCES elevation_map.cc
  DEPS foothold::core)
