# One program, build/foothold; each subcommand is a cmd_<name>.cc registering itself.
file(GLOB FOOTHOLD_CMD_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cc")
# Subcommands of optional parts are left out when the part is not built (area:command:option,
# the command's file cmd_<command with _ for ->.cc); the program names the option that builds a
# left-out one when it is asked for.
set(FOOTHOLD_LEFT_OUT_COMMANDS "")
foreach(optional IN ITEMS label:label:FOOTHOLD_WITH_LABEL simulation:scan:FOOTHOLD_WITH_SIM
                          simulation:walk:FOOTHOLD_WITH_SIM
                          simulation:walk-merge:FOOTHOLD_WITH_SIM
                          simulation:demo:FOOTHOLD_WITH_SIM
                          simulation:reproduce:FOOTHOLD_WITH_SIM)
  string(REPLACE ":" ";" triple "${optional}")
  list(GET triple 0 area)
  list(GET triple 1 cmd)
  list(GET triple 2 option)
  string(REPLACE "-" "_" cmd_file "${cmd}")
  if(NOT TARGET foothold::${area})
    list(REMOVE_ITEM FOOTHOLD_CMD_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/cmd_${cmd_file}.cc")
    list(APPEND FOOTHOLD_LEFT_OUT_COMMANDS "${cmd}:${option}")
  endif()
endforeach()
string(REPLACE ";" "," FOOTHOLD_LEFT_OUT_COMMANDS "${FOOTHOLD_LEFT_OUT_COMMANDS}")
add_executable(foothold main.cc pose_options.cc progress_bar.cc signal_cleanup.cc
                        ${FOOTHOLD_CMD_SOURCES})
set_target_properties(foothold PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
if(TARGET foothold::simulation)
  target_sources(foothold PRIVATE walk_output.cc)  # shared by walk, walk-merge and reproduce
endif()
set(FOOTHOLD_CLI_LIBS "")
foreach(layer IN LISTS FOOTHOLD_LAYERS ITEMS recording label)
  if(TARGET foothold::${layer})
    list(APPEND FOOTHOLD_CLI_LIBS foothold::${layer})
  endif()
endforeach()
target_link_libraries(foothold PRIVATE ${FOOTHOLD_CLI_LIBS} CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(foothold PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(foothold PRIVATE
  FOOTHOLD_LEFT_OUT_COMMANDS="${FOOTHOLD_LEFT_OUT_COMMANDS}"
  FOOTHOLD_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
foothold_warnings(foothold)
install(TARGETS foothold RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The docs that show the program's output, checked against it: docs/JSON.md's key tables and
# the commands of docs/GETTING_STARTED.md.
foothold_add_test(json_doc_test
    SOURCES test/json_doc_test.cc
    DEPS foothold::perception foothold::terrain foothold::recording nlohmann_json::nlohmann_json)
foothold_add_test(getting_started_test SOURCES test/getting_started_test.cc TIMEOUT 120)
foothold_add_test(cli_exit_status_test SOURCES test/cli_exit_status_test.cc
  DEPS foothold::learning foothold::perception foothold::terrain)
# The second round of hostile inputs (docs/RELIABILITY.md); its simulation cases when built.
foothold_add_test(hostile_input_cli_test SOURCES test/hostile_input_cli_test.cc
  DEPS foothold::perception foothold::terrain nlohmann_json::nlohmann_json)
if(TARGET hostile_input_cli_test AND TARGET foothold::simulation)
  target_compile_definitions(hostile_input_cli_test PRIVATE FOOTHOLD_TEST_WITH_SIM=1)
endif()
foothold_add_test(cli_help_test SOURCES test/cli_help_test.cc
  DEPS foothold::perception foothold::terrain)
# The progress bar: its unit test links the bar's source; the CLI test runs the long commands
# (those of the simulation part only when it is built).
foothold_add_test(progress_bar_test SOURCES test/progress_bar_test.cc progress_bar.cc
  DEPS foothold::base CLI11::CLI11)
if(TARGET progress_bar_test)
  target_include_directories(progress_bar_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
foothold_add_test(progress_cli_test SOURCES test/progress_cli_test.cc
  DEPS foothold::perception foothold::terrain nlohmann_json::nlohmann_json)
if(TARGET progress_cli_test AND TARGET foothold::simulation)
  target_compile_definitions(progress_cli_test PRIVATE FOOTHOLD_TEST_SIM_COMMANDS=1)
endif()
# Every test that runs the program, one executable per command or group of commands.
foothold_add_test(robot_cli_test SOURCES test/robot_cli_test.cc
  DEPS foothold::robot nlohmann_json::nlohmann_json)
foothold_add_test(map_cli_test SOURCES test/map_cli_test.cc
  DEPS foothold::perception nlohmann_json::nlohmann_json)
foothold_add_test(recording_cli_test SOURCES test/recording_cli_test.cc
  DEPS foothold::recording nlohmann_json::nlohmann_json)
foothold_add_test(compare_maps_cli_test SOURCES test/compare_maps_cli_test.cc
  DEPS foothold::perception foothold::terrain nlohmann_json::nlohmann_json)
foothold_add_test(probe_cli_test SOURCES test/probe_cli_test.cc
  DEPS foothold::planning nlohmann_json::nlohmann_json)
foothold_add_test(select_cli_test SOURCES test/select_cli_test.cc
  DEPS foothold::planning foothold::terrain nlohmann_json::nlohmann_json)
# `foothold view`, the `select --png` figure and `foothold export`.
foothold_add_test(figure_cli_test SOURCES test/figure_cli_test.cc test/export_cli_test.cc
  DEPS foothold::output foothold::terrain nlohmann_json::nlohmann_json)
foothold_add_test(learn_cli_test SOURCES test/learn_cli_test.cc
  DEPS foothold::learning nlohmann_json::nlohmann_json)
foothold_add_test(expert_cli_test SOURCES test/expert_cli_test.cc
  DEPS foothold::learning foothold::terrain nlohmann_json::nlohmann_json)
if(TARGET foothold::label)
  foothold_add_test(label_cli_test SOURCES test/label_cli_test.cc
    DEPS foothold::label foothold::terrain foothold::perception PkgConfig::CPP_HTTPLIB)
endif()
if(TARGET foothold::simulation)
  foothold_add_test(scan_cli_test SOURCES test/scan_cli_test.cc test/frames_cli_test.cc
    DEPS foothold::io nlohmann_json::nlohmann_json)
  foothold_add_test(walk_cli_test SOURCES test/walk_cli_test.cc
    DEPS nlohmann_json::nlohmann_json)
  foothold_add_test(walk_shard_cli_test SOURCES test/walk_shard_cli_test.cc
    DEPS nlohmann_json::nlohmann_json)
endif()
# foothold reproduce: a short run's page (tables, images, determinism) and its bad options.
if(TARGET foothold::simulation)
  foothold_add_test(reproduce_cli_test SOURCES test/reproduce_cli_test.cc TIMEOUT 300
    DEPS foothold::output nlohmann_json::nlohmann_json)
endif()
# The same page in a real browser from file:// (Debian's Chromium driven by playwright-core,
# web/test/), registered only when node, Chromium and playwright-core are there.
if(FOOTHOLD_BUILD_TESTS AND TARGET foothold::simulation)
  find_program(FOOTHOLD_NODE node)
  find_program(FOOTHOLD_CHROMIUM NAMES chromium chromium-browser)
  set(_foothold_playwright "${PROJECT_SOURCE_DIR}/web/node_modules/playwright-core/package.json")
  if(FOOTHOLD_NODE AND FOOTHOLD_CHROMIUM AND EXISTS "${_foothold_playwright}")
    add_test(NAME reproduce_page_browser
      COMMAND "${FOOTHOLD_NODE}" "${PROJECT_SOURCE_DIR}/web/test/reproduce_page_test.mjs"
              --cli "$<TARGET_FILE:foothold>" --chromium "${FOOTHOLD_CHROMIUM}"
              --work "${CMAKE_CURRENT_BINARY_DIR}/reproduce_page_test")
    set_tests_properties(reproduce_page_browser PROPERTIES TIMEOUT 300)
    message(STATUS "reproduce: browser test reproduce_page_browser registered (${FOOTHOLD_CHROMIUM})")
  else()
    set(_missing "")
    if(NOT FOOTHOLD_NODE)
      list(APPEND _missing "node")
    endif()
    if(NOT FOOTHOLD_CHROMIUM)
      list(APPEND _missing "chromium")
    endif()
    if(NOT EXISTS "${_foothold_playwright}")
      list(APPEND _missing "web/node_modules/playwright-core")
    endif()
    string(REPLACE ";" ", " _missing "${_missing}")
    message(STATUS "reproduce: browser test reproduce_page_browser NOT registered: missing "
                   "${_missing} (run scripts/setup.sh)")
  endif()
endif()
