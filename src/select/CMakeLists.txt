foothold_add_library(select
  SOURCES foothold_selector.cc
  DEPS foothold::features foothold::cost foothold::robot foothold::map)
foothold_add_test(select_test SOURCES test/foothold_selector_test.cc
  DEPS foothold::select foothold::terrain)
