# Shipped default weights read by `--weights default` (LoadWeightsOrPreset); may not exist.
set(FOOTHOLD_DEFAULT_WEIGHTS_FILE "${PROJECT_SOURCE_DIR}/data/weights/default.json" CACHE FILEPATH
    "Weights file used for --weights default")
foothold_add_library(cost
  SOURCES cost_weights.cc
  DEPS foothold::core foothold::features Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_definitions(foothold_cost PRIVATE
  FOOTHOLD_DEFAULT_WEIGHTS_FILE="${FOOTHOLD_DEFAULT_WEIGHTS_FILE}")
foothold_add_test(cost_test SOURCES test/cost_weights_test.cc DEPS foothold::cost)
