# Choosing a foothold: the feature vector of a candidate (Section 4), the per-leg cost W^T xi
# (Eq. 21-22), the selection around the default footholds (Section 6.1), the leg check and the
# leg and stance features. Needs Eigen only (and the layers below).
# Shipped default weights read by `--weights default` (LoadWeightsOrPreset); may not exist.
set(FOOTHOLD_DEFAULT_WEIGHTS_FILE "${PROJECT_SOURCE_DIR}/data/weights/default.json" CACHE FILEPATH
    "Weights file used for --weights default")
foothold_add_library(planning
  SOURCES
    feature_set.cc
    feature_vector.cc
    region_features.cc
    cost_weights.cc
    tree_ensemble.cc
    foothold_selector.cc
    body_fit.cc
    leg_check.cc
    checked_selection.cc
    map_layers.cc
    leg_features.cc
  DEPS foothold::perception foothold::robot Eigen3::Eigen nlohmann_json::nlohmann_json)
# The batched atan2 of the region evaluator vectorises only without errno and trapping semantics;
# neither changes a value (IEEE results, no reassociation).
set_source_files_properties(region_features.cc PROPERTIES COMPILE_OPTIONS
  "$<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno;-fno-trapping-math>")
# The build tree's programs read this file; an installed one share/foothold/weights/default.json,
# found at run time (shipped_data.h).
target_compile_definitions(foothold_planning PRIVATE
  FOOTHOLD_DEFAULT_WEIGHTS_FILE="${FOOTHOLD_DEFAULT_WEIGHTS_FILE}")
if(EXISTS "${FOOTHOLD_DEFAULT_WEIGHTS_FILE}")
  install(FILES "${FOOTHOLD_DEFAULT_WEIGHTS_FILE}" DESTINATION "${CMAKE_INSTALL_DATADIR}/foothold/weights"
          RENAME default.json)
endif()
foothold_add_test(planning_test
  SOURCES
    test/feature_vector_test.cc
    test/region_features_test.cc
    test/feature_set_test.cc
    test/cost_weights_test.cc
    test/tree_ensemble_test.cc
    test/foothold_selector_test.cc
    test/leg_check_test.cc
    test/leg_features_test.cc
    test/map_layers_test.cc
    test/terrain_exclusions_test.cc
    test/body_fit_test.cc
  DEPS foothold::planning foothold::terrain foothold::io)
