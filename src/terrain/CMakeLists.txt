foothold_add_library(terrain
  SOURCES terrain.cc training_terrain.cc rough_terrain.cc sample_terrain.cc
  DEPS foothold::base)
foothold_add_test(terrain_test SOURCES test/terrain_test.cc DEPS foothold::terrain)
