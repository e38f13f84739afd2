cmake_minimum_required(VERSION 3.25)
project(foothold VERSION 0.1.0 DESCRIPTION "Learned foothold selection for quadruped robots" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FOOTHOLD_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FOOTHOLD_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(FOOTHOLD_WITH_SIM "Build the MuJoCo simulation part" ON)
option(FOOTHOLD_WITH_LABEL "Build the local web page for a human expert (foothold label)" ON)
option(FOOTHOLD_WERROR "Treat compiler warnings as errors" ON)
# Sanitizers for every target, e.g. "address,undefined" (docs/RELIABILITY.md): any finding
# aborts the program, so a test that triggers one fails.
set(FOOTHOLD_SANITIZE "" CACHE STRING "Comma list of -fsanitize= checks for every target")
# libFuzzer targets (docs/FUZZING.md): needs clang; every library is built with coverage
# instrumentation (-fsanitize=fuzzer-no-link) so the fuzzers see inside them.
option(FOOTHOLD_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
if(FOOTHOLD_SANITIZE)
  add_compile_options(-fsanitize=${FOOTHOLD_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${FOOTHOLD_SANITIZE})
endif()
if(FOOTHOLD_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FOOTHOLD_BUILD_FUZZERS needs clang (configure with "
                        "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang; scripts/fuzz.sh does)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Real third-party terrain scans used by the tests (never modified).
set(FOOTHOLD_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the real terrain scans used by the tests")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(cmake/FootholdHelpers.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(dlib REQUIRED)
if(FOOTHOLD_WITH_SIM)
  find_package(mujoco REQUIRED)
endif()
if(FOOTHOLD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(FOOTHOLD_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
# Open3D is an independent reference reader for the tests and the benchmarks; no library links it.
if(FOOTHOLD_BUILD_TESTS OR FOOTHOLD_BUILD_BENCH)
  find_package(Open3D REQUIRED)
endif()

# Layers bottom to top (docs/ARCHITECTURE.md): each includes and links only those before it, which
# layers_test checks on every header and source.
set(FOOTHOLD_LAYERS base io robot terrain perception planning output learning simulation studies)
foreach(layer IN LISTS FOOTHOLD_LAYERS)
  # Without MuJoCo: no simulation and no walking trials (their subcommands are left out too).
  if(layer MATCHES "^(simulation|studies)$" AND NOT FOOTHOLD_WITH_SIM)
    continue()
  endif()
  add_subdirectory(src/${layer})
endforeach()

add_subdirectory(apps/foothold)
option(FOOTHOLD_BUILD_PYTHON "Build the Python module (pybind11)" ON)
if(FOOTHOLD_BUILD_PYTHON AND EXISTS "${PROJECT_SOURCE_DIR}/python/CMakeLists.txt")
  add_subdirectory(python)
endif()
if(FOOTHOLD_BUILD_BENCH AND EXISTS "${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt")
  add_subdirectory(bench)
endif()
if(FOOTHOLD_BUILD_FUZZERS)
  enable_testing()  # the fuzz smoke tests, also when the test suite is not built
  add_subdirectory(fuzz)
endif()

# Exported CMake package: find_package(foothold COMPONENTS planning ...) gives foothold::planning and
# the components it links, looking only for their third-party packages. Install components: one
# per library (its archive and foothold_<area>Targets.cmake), `devel` for the headers and the
# package config; `cmake --install` without --component installs everything.
install(DIRECTORY include/foothold DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT devel)
foothold_config_component_table(FOOTHOLD_CONFIG_COMPONENT_TABLE)
configure_package_config_file(cmake/footholdConfig.cmake.in
  "${PROJECT_BINARY_DIR}/footholdConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/foothold)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/footholdConfigVersion.cmake"
  COMPATIBILITY SameMajorVersion)
install(FILES "${PROJECT_BINARY_DIR}/footholdConfig.cmake" "${PROJECT_BINARY_DIR}/footholdConfigVersion.cmake"
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/foothold COMPONENT devel)
foothold_check_umbrella_headers()

# The include graph against the layers (scripts/check_layers.py): fails on an include that points
# up; its self-test runs it on a small tree with one.
if(FOOTHOLD_BUILD_TESTS)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME layers_test COMMAND Python3::Interpreter
                                    "${PROJECT_SOURCE_DIR}/scripts/check_layers.py")
  add_test(NAME layers_test_finds_an_upward_include COMMAND Python3::Interpreter
                                    "${PROJECT_SOURCE_DIR}/scripts/check_layers.py" --self-test)
endif()

# Programs built against the installed package (testing/consumer/).
if(FOOTHOLD_BUILD_TESTS)
  add_subdirectory(testing/consumer)
endif()
