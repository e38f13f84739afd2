# foothold_add_library(<area> SOURCES ... DEPS ...)
#   Builds library target foothold_<area> (alias foothold::<area>), public headers under include/.
function(foothold_add_library area)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target foothold_${area})
  add_library(${target} ${ARG_SOURCES})
  add_library(foothold::${area} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${area} OUTPUT_NAME foothold_${area})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  foothold_warnings(${target})
  install(TARGETS ${target} EXPORT footholdTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

function(foothold_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  if(FOOTHOLD_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  # Sanitizer instrumentation keeps clang from vectorising the loops that ask for it
  # (#pragma omp simd); that is expected there, not a defect of the code.
  if(FOOTHOLD_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    target_compile_options(${target} PRIVATE -Wno-pass-failed)
  endif()
endfunction()

# foothold_add_test(<name> SOURCES ... DEPS ...)
#   A GoogleTest executable registered with CTest (one CTest test per TEST()).
function(foothold_add_test name)
  if(NOT FOOTHOLD_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main Threads::Threads)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/testing)
  target_compile_definitions(${name} PRIVATE
    FOOTHOLD_SHARED_DATA_DIR="${FOOTHOLD_SHARED_DATA_DIR}"
    FOOTHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FOOTHOLD_CLI="$<TARGET_FILE:foothold>")
  foothold_warnings(${name})
  # Tests that run the built program (RunCli, FOOTHOLD_CLI) need it built first; the others do
  # not wait for it, so a subcommand that fails to build blocks only the CLI tests.
  set(runs_cli FALSE)
  foreach(src IN LISTS ARG_SOURCES)
    get_filename_component(path "${src}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${path}")
    file(STRINGS "${path}" hits REGEX "RunCli|FOOTHOLD_CLI")
    if(hits)
      set(runs_cli TRUE)
    endif()
  endforeach()
  if(runs_cli)
    add_dependencies(${name} foothold)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${ARG_TIMEOUT})
endfunction()
