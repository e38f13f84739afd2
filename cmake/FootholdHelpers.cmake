# The package each third-party target a library links comes from, as the installed config finds
# it: "NAME;ARGS..." for find_dependency, or "pkg-config;MODULE" for a pkg-config module (its
# imported target PkgConfig::<PREFIX> is recreated by the config). One place: a library that links
# a target not listed here is a configure error, so the installed package cannot miss it.
set(_foothold_package_Eigen3::Eigen "Eigen3;3.4;NO_MODULE")
set(_foothold_package_Threads::Threads "Threads")
set(_foothold_package_nlohmann_json::nlohmann_json "nlohmann_json;3")
set(_foothold_package_yaml-cpp "yaml-cpp")
set(_foothold_package_dlib::dlib "dlib")
set(_foothold_package_mujoco::mujoco "mujoco")
set(_foothold_package_PNG::PNG "PNG")
set(_foothold_package_ZLIB::ZLIB "ZLIB")
set(_foothold_package_PkgConfig::CPP_HTTPLIB "pkg-config;cpp-httplib")
set(_foothold_package_PkgConfig::URDFDOM "pkg-config;urdfdom")
set(_foothold_package_PkgConfig::OROCOS_KDL "pkg-config;orocos-kdl")
set(_foothold_package_PkgConfig::TINYXML "pkg-config;tinyxml")
set(_foothold_package_PkgConfig::XGBOOST "pkg-config;xgboost")
set(_foothold_package_BZip2::BZip2 "BZip2")
set(_foothold_package_PkgConfig::LZ4 "pkg-config;liblz4")
set(_foothold_package_PkgConfig::ZSTD "pkg-config;libzstd")
set(_foothold_package_SQLite::SQLite3 "SQLite3")
set(_foothold_package_PkgConfig::CAIRO "pkg-config;cairo-ft")
set(_foothold_third_party_targets Eigen3::Eigen Threads::Threads nlohmann_json::nlohmann_json
    yaml-cpp dlib::dlib mujoco::mujoco PNG::PNG ZLIB::ZLIB PkgConfig::CPP_HTTPLIB
    PkgConfig::URDFDOM PkgConfig::OROCOS_KDL PkgConfig::TINYXML PkgConfig::XGBOOST BZip2::BZip2
    PkgConfig::LZ4 PkgConfig::ZSTD SQLite::SQLite3 PkgConfig::CAIRO)

# foothold_add_library(<area> SOURCES ... DEPS ... PRIVATE_DEPS ...)
#   Builds library target foothold_<area> (alias foothold::<area>), public headers under include/.
#   Installs it as component <area> of the CMake package (install component <area>: the library
#   and its foothold_<area>Targets.cmake) and records, for the package config, the foothold
#   components it links and the third-party packages it needs. Both DEPS and PRIVATE_DEPS count:
#   the libraries are static, so a PRIVATE dependency is still linked into every consumer
#   ($<LINK_ONLY:...> in the exported link interface).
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

  set(components "")
  set(packages "")
  foreach(dep IN LISTS ARG_DEPS ARG_PRIVATE_DEPS)
    if(dep MATCHES "^foothold::(.+)$")
      list(APPEND components ${CMAKE_MATCH_1})
    elseif(DEFINED _foothold_package_${dep})
      list(GET _foothold_package_${dep} 0 package)
      if(package STREQUAL "pkg-config")
        list(GET _foothold_package_${dep} 1 package)
      endif()
      list(APPEND packages ${package})
    else()
      message(FATAL_ERROR "foothold_add_library(${area}): no package known for '${dep}'; add it "
                          "to the table at the top of cmake/FootholdHelpers.cmake")
    endif()
  endforeach()
  list(REMOVE_DUPLICATES components)
  list(REMOVE_DUPLICATES packages)
  set_property(GLOBAL APPEND PROPERTY FOOTHOLD_COMPONENTS ${area})
  set_property(GLOBAL PROPERTY FOOTHOLD_COMPONENT_${area}_COMPONENTS "${components}")
  set_property(GLOBAL PROPERTY FOOTHOLD_COMPONENT_${area}_PACKAGES "${packages}")

  install(TARGETS ${target} EXPORT foothold_${area}Targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT ${area}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT ${area})
  install(EXPORT foothold_${area}Targets NAMESPACE foothold:: FILE foothold_${area}Targets.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/foothold COMPONENT ${area})
endfunction()

# The foothold components `components` need, directly or through each other, in the order they
# were added (dependency order), into `out`.
function(foothold_component_closure out)
  set(needed "")
  set(stack ${ARGN})
  while(stack)
    list(POP_FRONT stack component)
    if(NOT component IN_LIST needed)
      list(APPEND needed ${component})
      get_property(deps GLOBAL PROPERTY FOOTHOLD_COMPONENT_${component}_COMPONENTS)
      list(APPEND stack ${deps})
    endif()
  endwhile()
  get_property(all GLOBAL PROPERTY FOOTHOLD_COMPONENTS)
  set(ordered "")
  foreach(component IN LISTS all)
    if(component IN_LIST needed)
      list(APPEND ordered ${component})
    endif()
  endforeach()
  set(${out} "${ordered}" PARENT_SCOPE)
endfunction()

# The package config's table of components (cmake/footholdConfig.cmake.in): for each component in
# dependency order, the components it links and the third-party packages it needs, and how each
# package is found; into `out` as CMake code.
function(foothold_config_component_table out)
  get_property(all GLOBAL PROPERTY FOOTHOLD_COMPONENTS)
  set(code "set(_foothold_components \"${all}\")\n")
  set(all_packages "")
  foreach(component IN LISTS all)
    get_property(deps GLOBAL PROPERTY FOOTHOLD_COMPONENT_${component}_COMPONENTS)
    get_property(packages GLOBAL PROPERTY FOOTHOLD_COMPONENT_${component}_PACKAGES)
    string(APPEND code "set(_foothold_${component}_components \"${deps}\")\n"
                       "set(_foothold_${component}_packages \"${packages}\")\n")
    list(APPEND all_packages ${packages})
  endforeach()
  list(REMOVE_DUPLICATES all_packages)
  foreach(target IN LISTS _foothold_third_party_targets)
    set(how "${_foothold_package_${target}}")
    list(GET how 0 package)
    if(package STREQUAL "pkg-config")
      list(GET how 1 package)
      string(REGEX REPLACE "^PkgConfig::" "" prefix "${target}")
      set(how "pkg-config;${prefix}")
    endif()
    if(package IN_LIST all_packages)
      string(APPEND code "set(_foothold_find_${package} \"${how}\")\n")
    endif()
  endforeach()
  set(${out} "${code}" PARENT_SCOPE)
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

# Fails the configure step when an umbrella header is out of date: include/foothold/<layer>.h
# must include every header of its folder include/foothold/<layer>/ (learning/label.h those of
# include/foothold/learning/label/), and include/foothold/foothold.h every umbrella header.
function(foothold_check_umbrella_headers)
  set(root "${PROJECT_SOURCE_DIR}/include/foothold")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${root}/foothold.h")
  file(READ "${root}/foothold.h" all_text)
  file(GLOB_RECURSE folders LIST_DIRECTORIES true RELATIVE "${root}" "${root}/*")
  list(FILTER folders EXCLUDE REGEX "\\.h$")
  foreach(folder IN LISTS folders)
    set(umbrella "${root}/${folder}.h")
    if(NOT EXISTS "${umbrella}")
      message(FATAL_ERROR "include/foothold/${folder}.h is missing: add the umbrella header "
                          "of include/foothold/${folder}/ and include it in foothold.h")
    endif()
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${umbrella}")
    file(READ "${umbrella}" text)
    file(GLOB headers RELATIVE "${PROJECT_SOURCE_DIR}/include" CONFIGURE_DEPENDS
         "${root}/${folder}/*.h")
    foreach(sub IN LISTS folders)  # a subfolder's umbrella is listed in foothold.h only
      list(REMOVE_ITEM headers "foothold/${sub}.h")
    endforeach()
    foreach(header IN LISTS headers "foothold/${folder}.h")
      if(header STREQUAL "foothold/${folder}.h")
        set(in_text "${all_text}")
        set(in_file "include/foothold/foothold.h")
      else()
        set(in_text "${text}")
        set(in_file "include/foothold/${folder}.h")
      endif()
      string(FIND "${in_text}" "#include \"${header}\"" at)
      if(at EQUAL -1)
        message(FATAL_ERROR "${in_file} does not include ${header}; add it")
      endif()
    endforeach()
  endforeach()
endfunction()
