# Installs parts of a foothold build into a fresh prefix, then configures, builds and runs a small
# project against that installed package and compares what it prints with the expected output.
#   cmake -DBUILD_DIR=... -DPREFIX=... -DCOMPONENTS=a,b,... -DPROJECT_DIR=... -DWORK_DIR=...
#         -DCXX_COMPILER=... [-DCXX_LAUNCHER=...] [-DDISABLE_PACKAGES=Open3D,dlib,...]
#         -DEXPECTED=file -DPROGRAM=name [-DDOC=file -DDOC_SOURCE=file] [-DRELOCATE=ON
#         -DPYTHON=python3] -P run_consumer.cmake
# COMPONENTS are install components (cmake --install --component), or ALL for a plain
# `cmake --install` (the program, the Python module and the shipped data too); DISABLE_PACKAGES
# are made unfindable for the consumer (CMAKE_DISABLE_FIND_PACKAGE_<name>), so finding one of them
# fails.
# RELOCATE: the installed prefix is moved to a new folder outside the build and source trees (in
# the system's temporary folder) before the consumer is built there; the consumer, the installed
# `foothold` and (with PYTHON) the installed Python module run from that folder and must find the
# shipped data in the moved prefix. The consumer's output is compared with "<prefix>" standing for
# the moved prefix.
cmake_minimum_required(VERSION 3.25)
foreach(var BUILD_DIR PREFIX COMPONENTS PROJECT_DIR WORK_DIR CXX_COMPILER EXPECTED PROGRAM)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_consumer.cmake: -D${var}=... is required")
  endif()
endforeach()

set(RUN_DIR "${CMAKE_CURRENT_BINARY_DIR}")
function(run step)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY "${RUN_DIR}" RESULT_VARIABLE code
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "consumer: ${step} failed (${code}):\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

# The program shown in a document (README.md) must be the one built here, character for character.
if(DOC)
  file(READ "${DOC}" doc_text)
  file(READ "${DOC_SOURCE}" source_text)
  string(FIND "${doc_text}" "${source_text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "consumer: ${DOC} does not show ${DOC_SOURCE} as it is; copy it there")
  endif()
endif()

file(REMOVE_RECURSE "${PREFIX}" "${WORK_DIR}")
if(COMPONENTS STREQUAL "ALL")
  run("install" "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${PREFIX}")
else()
  string(REPLACE "," ";" COMPONENTS "${COMPONENTS}")
  foreach(component IN LISTS COMPONENTS)
    run("install of component ${component}"
        "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${PREFIX}" --component ${component})
  endforeach()
endif()
if(RELOCATE)
  include("${CMAKE_CURRENT_LIST_DIR}/relocate.cmake")
  relocate_prefix()  # sets PREFIX, WORK_DIR and RUN_DIR to the new folder
endif()

set(args -S "${PROJECT_DIR}" -B "${WORK_DIR}" -DCMAKE_BUILD_TYPE=Release
    "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_PREFIX_PATH=${PREFIX}")
if(CXX_LAUNCHER)
  list(APPEND args "-DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_LAUNCHER}")
endif()
# Libraries built with sanitizers (FOOTHOLD_SANITIZE) link only into a program built with them.
if(SANITIZE)
  list(APPEND args "-DCMAKE_CXX_FLAGS=-fsanitize=${SANITIZE}"
                   "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=${SANITIZE}")
endif()
if(DISABLE_PACKAGES)
  string(REPLACE "," ";" DISABLE_PACKAGES "${DISABLE_PACKAGES}")
  foreach(package IN LISTS DISABLE_PACKAGES)
    list(APPEND args "-DCMAKE_DISABLE_FIND_PACKAGE_${package}=ON")
  endforeach()
endif()
run("configure" "${CMAKE_COMMAND}" ${args})
run("build" "${CMAKE_COMMAND}" --build "${WORK_DIR}")
run("run" "${WORK_DIR}/${PROGRAM}")
file(READ "${EXPECTED}" expected)
if(RELOCATE)
  string(REPLACE "${PREFIX}" "<prefix>" run_output "${run_output}")
  check_relocated_programs()
endif()
if(NOT run_output STREQUAL expected)
  message(FATAL_ERROR "consumer: ${PROGRAM} printed\n${run_output}\nexpected\n${expected}")
endif()
message(STATUS "consumer: ${PROGRAM} printed the expected output:\n${run_output}")
if(RELOCATE)
  file(REMOVE_RECURSE "${RUN_DIR}")
endif()
