# libFuzzer targets, one per reader of a file or request format (docs/FUZZING.md).
# Each target fuzz_<name> is built from <name>_fuzz.cc and gets a CTest smoke test
# fuzz_smoke_<name> that fuzzes it for FOOTHOLD_FUZZ_SMOKE_SECONDS from its seed corpus:
# fuzz/corpus/<name>/ (small files made for it) plus the real files listed per target below.
set(FOOTHOLD_FUZZ_SMOKE_SECONDS 30 CACHE STRING "Seconds each fuzz smoke test runs")
# Largest input the fuzzers generate [bytes]; larger seeds (the real clouds) are cut to it.
set(FOOTHOLD_FUZZ_MAX_LEN 1048576 CACHE STRING "libFuzzer -max_len for every target")

set(shared "${FOOTHOLD_SHARED_DATA_DIR}")
set(seeds_pcd "${shared}/plane_seg/anymal_ori_entrance_stair_climb_06.pcd"
              "${shared}/plane_seg/terrain_med.pcd" "${shared}/plane_seg/tilted-steps.pcd")
set(seeds_png "${shared}/elevation_mapping_cupy/real_stairs_125cm.png"
              "${shared}/elevation_mapping_cupy/elevationMap_9_308cm.png")
file(GLOB seeds_weights_json "${PROJECT_SOURCE_DIR}/data/weights/*.json")
file(GLOB seeds_robot_file "${PROJECT_SOURCE_DIR}/data/robots/*.json"
                           "${PROJECT_SOURCE_DIR}/data/robots/*.yaml")
file(GLOB seeds_urdf "${PROJECT_SOURCE_DIR}/data/robots/*.urdf")

# foothold_add_fuzzer(<name> DEPS ...): fuzz_<name> and its smoke test; skipped (with a
# message) while <name>_fuzz.cc does not exist.
function(foothold_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  set(source "${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzz.cc")
  if(NOT EXISTS "${source}")
    message(STATUS "fuzz: ${name}_fuzz.cc not found, fuzz_${name} not built")
    return()
  endif()
  add_executable(fuzz_${name} "${source}")
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_DEPS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/testing)
  target_compile_definitions(fuzz_${name} PRIVATE FOOTHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  foothold_warnings(fuzz_${name})
  add_dependencies(fuzzers fuzz_${name})

  # Seeds: the committed corpus plus real files, linked into one folder of the build tree.
  set(seed_dir "${CMAKE_CURRENT_BINARY_DIR}/seeds/${name}")
  file(MAKE_DIRECTORY "${seed_dir}")
  file(GLOB committed "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}/*")
  foreach(seed IN LISTS committed seeds_${name})
    if(EXISTS "${seed}")
      get_filename_component(base "${seed}" NAME)
      file(CREATE_LINK "${seed}" "${seed_dir}/${base}" SYMBOLIC)
    endif()
  endforeach()
  set(work_dir "${CMAKE_CURRENT_BINARY_DIR}/work/${name}")
  add_test(NAME fuzz_smoke_${name}
    COMMAND "${CMAKE_COMMAND}" -E env "ASAN_OPTIONS=detect_leaks=1"
            "${PROJECT_SOURCE_DIR}/scripts/fuzz_run.sh" "$<TARGET_FILE:fuzz_${name}>"
            "${FOOTHOLD_FUZZ_SMOKE_SECONDS}" "${FOOTHOLD_FUZZ_MAX_LEN}" "${work_dir}" "${seed_dir}")
  set_tests_properties(fuzz_smoke_${name} PROPERTIES
    TIMEOUT 600 LABELS fuzz)
endfunction()

add_custom_target(fuzzers)
foothold_add_fuzzer(pcd DEPS foothold::io)
foothold_add_fuzzer(ply DEPS foothold::io)
foothold_add_fuzzer(xyz DEPS foothold::io)
foothold_add_fuzzer(map_file DEPS foothold::planning)
foothold_add_fuzzer(label_jsonl DEPS foothold::learning)
foothold_add_fuzzer(weights_json DEPS foothold::planning)
foothold_add_fuzzer(boosted_weights DEPS foothold::planning)
foothold_add_fuzzer(robot_file DEPS foothold::robot)
foothold_add_fuzzer(urdf DEPS foothold::robot)
foothold_add_fuzzer(label_request DEPS foothold::label foothold::terrain foothold::perception)
foothold_add_fuzzer(png DEPS foothold::output)
foothold_add_fuzzer(frame_poses DEPS foothold::io)
foothold_add_fuzzer(depth_image DEPS foothold::io)
foothold_add_fuzzer(ros1_bag DEPS foothold::recording)
foothold_add_fuzzer(mcap DEPS foothold::recording)
foothold_add_fuzzer(cdr DEPS foothold::recording)
foothold_add_fuzzer(rosbag2_sqlite DEPS foothold::recording)
foothold_add_fuzzer(rosbag2_metadata DEPS foothold::recording)
if(TARGET foothold::simulation)
  foothold_add_fuzzer(walk_shard DEPS foothold::simulation)
endif()
