# foothold_bench: Google Benchmark timings of the hot path (docs/PERFORMANCE.md). Not a test.
add_executable(foothold_bench foothold_bench.cc)
target_link_libraries(foothold_bench PRIVATE
  foothold::planning foothold::terrain Open3D::Open3D benchmark::benchmark
  Threads::Threads)
set_target_properties(foothold_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bench")
foothold_warnings(foothold_bench)
# Per-frame mapping needs a simulated TOF frame: only with the MuJoCo part.
if(TARGET foothold::simulation)
  target_sources(foothold_bench PRIVATE frame_update.cc)
  target_link_libraries(foothold_bench PRIVATE foothold::simulation foothold::robot)
endif()

# foothold_bench_sim: one simulated TOF frame (docs/SIMULATION.md); only with the MuJoCo part.
if(TARGET foothold::simulation)
  add_executable(foothold_bench_sim bench_sim.cc)
  target_link_libraries(foothold_bench_sim PRIVATE
    foothold::simulation foothold::robot foothold::terrain benchmark::benchmark Threads::Threads)
  set_target_properties(foothold_bench_sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bench")
  foothold_warnings(foothold_bench_sim)
endif()

# foothold_real_data: the selection on real maps over random poses (docs/REAL_DATA.md). Not a test.
add_executable(foothold_real_data real_data.cc)
target_link_libraries(foothold_real_data PRIVATE foothold::planning foothold::robot
  foothold::terrain)
set_target_properties(foothold_real_data PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bench")
foothold_warnings(foothold_real_data)
