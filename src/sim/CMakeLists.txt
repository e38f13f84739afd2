# Debian's libmujoco-dev 2.2.2 exports mujoco::mujoco with /usr/include/libqhull_r/ in its
# include path, a folder that package does not install; CMake refuses a non-existent path, so
# keep only the folders that exist.
if(TARGET mujoco::mujoco)
  get_target_property(_foothold_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  set(_foothold_mujoco_existing "")
  foreach(_dir IN LISTS _foothold_mujoco_includes)
    if(EXISTS "${_dir}")
      list(APPEND _foothold_mujoco_existing "${_dir}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${_foothold_mujoco_existing}")
endif()

foothold_add_library(sim
  SOURCES robot_mjcf.cc terrain_mjcf.cc world.cc tof_camera.cc tof_scan.cc offscreen_render.cc
  DEPS foothold::robot foothold::terrain foothold::core
  PRIVATE_DEPS mujoco::mujoco)
foothold_add_test(sim_test
  SOURCES test/robot_mjcf_test.cc test/world_test.cc test/terrain_mjcf_test.cc test/tof_test.cc
          test/urdf_world_test.cc test/frame_registration_test.cc test/incremental_map_tof_test.cc
  DEPS foothold::sim foothold::map foothold::features)
foothold_add_test(sim_cli_test
  SOURCES test/scan_cli_test.cc test/frames_cli_test.cc
  DEPS foothold::io nlohmann_json::nlohmann_json)
# The offscreen picture (EGL, skipped with its reason where there is none).
foothold_add_test(offscreen_render_test
  SOURCES test/offscreen_render_test.cc
  DEPS foothold::sim foothold::terrain)
