# One program, build/foothold; each subcommand is a cmd_<name>.cc registering itself.
file(GLOB FOOTHOLD_CMD_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cc")
# Subcommands of optional parts are left out when the part is not built.
foreach(optional IN ITEMS label:label)
  string(REPLACE ":" ";" pair "${optional}")
  list(GET pair 0 area)
  list(GET pair 1 cmd)
  if(NOT TARGET foothold::${area})
    list(REMOVE_ITEM FOOTHOLD_CMD_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/cmd_${cmd}.cc")
  endif()
endforeach()
add_executable(foothold main.cc pose_options.cc selection_output.cc ${FOOTHOLD_CMD_SOURCES})
set_target_properties(foothold PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
set(FOOTHOLD_CLI_LIBS foothold::core)
foreach(area robot io terrain map features cost select report learn expert sim walk label)
  if(TARGET foothold::${area})
    list(APPEND FOOTHOLD_CLI_LIBS foothold::${area})
  endif()
endforeach()
target_link_libraries(foothold PRIVATE ${FOOTHOLD_CLI_LIBS} CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(foothold PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
foothold_warnings(foothold)
install(TARGETS foothold RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The docs that show the program's output, checked against it: docs/JSON.md's key tables and
# the commands of docs/GETTING_STARTED.md.
if(TARGET foothold::terrain)
  foothold_add_test(json_doc_test
    SOURCES test/json_doc_test.cc
    DEPS foothold::map foothold::terrain nlohmann_json::nlohmann_json)
endif()
foothold_add_test(getting_started_test SOURCES test/getting_started_test.cc TIMEOUT 120)
foothold_add_test(cli_exit_status_test SOURCES test/cli_exit_status_test.cc
  DEPS foothold::learn foothold::map foothold::terrain)
foothold_add_test(cli_help_test SOURCES test/cli_help_test.cc
  DEPS foothold::map foothold::terrain)
