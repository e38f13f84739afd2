# The simulated world (MuJoCo), the TOF camera and the walking experiment of Section 6.2.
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

foothold_add_library(simulation
  SOURCES
    robot_mjcf.cc
    terrain_mjcf.cc
    world.cc
    tof_camera.cc
    tof_scan.cc
    offscreen_render.cc
    gait.cc
    walk_map.cc
    foothold_strategy.cc
    failure.cc
    trial.cc
    experiment.cc
    json_fields.cc
    walk_files.cc
    walk_figures.cc
    localisation.cc
    robot_figures.cc
  DEPS foothold::planning foothold::output foothold::terrain foothold::robot
  PRIVATE_DEPS mujoco::mujoco Threads::Threads)
# The camera's frames registered and mapped (perception tested on the simulated TOF camera) sit
# here, where the camera is.
foothold_add_test(simulation_test
  SOURCES
    test/robot_mjcf_test.cc
    test/world_test.cc
    test/terrain_mjcf_test.cc
    test/tof_test.cc
    test/urdf_world_test.cc
    test/frame_registration_test.cc
    test/graph_registration_test.cc
    test/incremental_map_tof_test.cc
    test/walk_test.cc
    test/localisation_test.cc
  DEPS foothold::simulation)
foothold_add_test(walk_files_test SOURCES test/walk_files_test.cc DEPS foothold::simulation)
foothold_add_test(robot_figures_test SOURCES test/robot_figures_test.cc DEPS foothold::simulation)
# The offscreen picture (EGL, skipped with its reason where there is none).
foothold_add_test(offscreen_render_test
  SOURCES test/offscreen_render_test.cc
  DEPS foothold::simulation foothold::terrain)
