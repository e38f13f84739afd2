# Shipped default weights read by `--weights default` (LoadWeightsOrPreset); may not exist.
set(FOOTHOLD_DEFAULT_WEIGHTS_FILE "${PROJECT_SOURCE_DIR}/data/weights/default.json" CACHE FILEPATH
    "Weights file used for --weights default")
foothold_add_library(cost
  SOURCES cost_weights.cc
  DEPS foothold::core foothold::features Eigen3::Eigen nlohmann_json::nlohmann_json)
# The installed copy, found when the build's file is gone (an installed program).
set(FOOTHOLD_INSTALLED_WEIGHTS_FILE "${CMAKE_INSTALL_FULL_DATADIR}/foothold/weights/default.json")
target_compile_definitions(foothold_cost PRIVATE
  FOOTHOLD_DEFAULT_WEIGHTS_FILE="${FOOTHOLD_DEFAULT_WEIGHTS_FILE}"
  FOOTHOLD_INSTALLED_WEIGHTS_FILE="${FOOTHOLD_INSTALLED_WEIGHTS_FILE}")
if(EXISTS "${FOOTHOLD_DEFAULT_WEIGHTS_FILE}")
  install(FILES "${FOOTHOLD_DEFAULT_WEIGHTS_FILE}" DESTINATION "${CMAKE_INSTALL_DATADIR}/foothold/weights"
          RENAME default.json)
endif()
foothold_add_test(cost_test SOURCES test/cost_weights_test.cc DEPS foothold::cost)
