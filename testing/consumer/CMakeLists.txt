# Programs built against the installed package, as another project would (README.md, "Using the
# library"). Each test installs the needed install components of this build into its own prefix
# under the build folder, then configures, builds and runs a small project there.
#   consumer_select: find_package(foothold COMPONENTS planning) with Open3D, dlib and MuJoCo made
#     unfindable; links foothold::planning only and prints the footholds it selects (the README's
#     example, checked to be shown there as it is). Installs only planning and the components it
#     links.
#   consumer_label: find_package(foothold) (every component) and links foothold::label, whose
#     cpp-httplib comes from pkg-config; uses the umbrella header foothold/foothold.h.
#   consumer_relocated: the whole install (`cmake --install` without --component: the program,
#     the Python module, the robots, the weights, the label page) moved to a new folder outside
#     the build and source trees; a program linking foothold::planning built there, the installed
#     `foothold` and the installed Python module find the robots and the default weights in the
#     moved prefix (docs/ARCHITECTURE.md, "Shipped data"), and the prefix holds only the label
#     page's files of web/node_modules.
# Both need the libraries built (scripts/setup.sh builds everything).
foothold_component_closure(select_components planning)
get_property(all_components GLOBAL PROPERTY FOOTHOLD_COMPONENTS)

# ARGN: a document that must show the program's main.cc as it is. `components` ALL: a plain
# `cmake --install`, moved elsewhere before the consumer is built (RELOCATE).
function(foothold_add_consumer_test name program components disabled)
  set(relocate OFF)
  if(components STREQUAL "ALL")
    set(relocate ON)
  else()
    string(REPLACE ";" "," components "devel;${components}")
  endif()
  string(REPLACE ";" "," disabled "${disabled}")
  add_test(NAME ${name}
    COMMAND "${CMAKE_COMMAND}"
      "-DBUILD_DIR=${PROJECT_BINARY_DIR}"
      "-DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/${name}/prefix"
      "-DCOMPONENTS=${components}"
      "-DPROJECT_DIR=${CMAKE_CURRENT_SOURCE_DIR}/${program}"
      "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${name}/build"
      "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
      "-DCXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
      "-DSANITIZE=${FOOTHOLD_SANITIZE}"
      "-DDISABLE_PACKAGES=${disabled}"
      "-DEXPECTED=${CMAKE_CURRENT_SOURCE_DIR}/${program}/expected.txt"
      "-DPROGRAM=${program}_consumer"
      "-DDOC=${ARGN}"
      "-DDOC_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/${program}/main.cc"
      "-DRELOCATE=${relocate}"
      "-DPYTHON=$<$<TARGET_EXISTS:foothold_python>:${Python3_EXECUTABLE}>"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake")
  # `cmake --install` writes install_manifest_<component>.txt into the build folder.
  set_tests_properties(${name} PROPERTIES TIMEOUT 300 RESOURCE_LOCK foothold_install)
endfunction()

foothold_add_consumer_test(consumer_select select "${select_components}" "Open3D;dlib;mujoco"
                           "${PROJECT_SOURCE_DIR}/README.md")
if(TARGET foothold_label)
  foothold_add_consumer_test(consumer_label label "${all_components}" "")
endif()
foothold_add_consumer_test(consumer_relocated relocated ALL "")
