# What the robot knows of the terrain: the 2.5D elevation map (Section 3.1) and its file,
# elevation images, hole filling, the registration of camera frames to the map so far, and the
# normals and curvature of every cell (Section 3.2). Needs Eigen only (and io's readers).
foothold_add_library(perception
  SOURCES
    elevation_map.cc
    map_coverage.cc
    mixed_pixels.cc
    elevation_image.cc
    hole_filling.cc
    map_io.cc
    frame_registration.cc
    pose_fusion.cc
    map_comparison.cc
    pose_graph.cc
    graph_registration.cc
    pca.cc
    symmetric_eigen3.cc
    cell_disk.cc
    point_buckets.cc
    feature_map.cc
    feature_map_reference.cc
    feature_map_fast.cc
    disk_pca_rows.cc
    terrain_features.cc
    incremental_map.cc
    pose_filter.cc
    live_map.cc
  DEPS foothold::io Threads::Threads)
# The tests compare with analytic terrains (foothold::terrain, a layer below) and read clouds.
# The 7-Scenes registrations take about a minute each in Release and several under the
# sanitizers: a longer limit than the default 600 s per test.
foothold_add_test(perception_test TIMEOUT 1800
  SOURCES
    test/map_test.cc
    test/map_coverage_test.cc
    test/mixed_pixels_test.cc
    test/elevation_image_test.cc
    test/hole_filling_test.cc
    test/frame_registration_target_test.cc
    test/pose_fusion_test.cc
    test/rgbd_registration_test.cc
    test/map_comparison_test.cc
    test/pose_graph_test.cc
    test/graph_registration_test.cc
    test/symmetric_eigen3_test.cc
    test/feature_map_test.cc
    test/terrain_features_test.cc
    test/incremental_map_test.cc
    test/pose_filter_test.cc
    test/live_map_test.cc
  DEPS foothold::perception foothold::terrain foothold::io nlohmann_json::nlohmann_json)
