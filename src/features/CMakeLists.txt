foothold_add_library(features
  SOURCES
    pca.cc
    symmetric_eigen3.cc
    cell_disk.cc
    point_buckets.cc
    feature_map.cc
    feature_map_reference.cc
    feature_map_fast.cc
    disk_pca_rows.cc
    region_features.cc
    terrain_features.cc
    feature_vector.cc
    feature_set.cc
    incremental_map.cc
  DEPS foothold::map Threads::Threads)
# The batched atan2 of the region evaluator vectorises only without errno and trapping semantics;
# neither changes a value (IEEE results, no reassociation).
set_source_files_properties(region_features.cc PROPERTIES COMPILE_OPTIONS
  "$<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno;-fno-trapping-math>")
foothold_add_test(features_test
  SOURCES
    test/symmetric_eigen3_test.cc
    test/feature_map_test.cc
    test/terrain_features_test.cc
    test/feature_vector_test.cc
    test/region_features_test.cc
    test/feature_set_test.cc
    test/incremental_map_test.cc
  DEPS foothold::features foothold::terrain foothold::io)
foothold_add_test(features_cli_test
  SOURCES test/probe_cli_test.cc
  DEPS foothold::features foothold::map nlohmann_json::nlohmann_json)
