# The Python module `foothold` (pybind11): the library's API with NumPy arrays in and out.
# Built into ${PROJECT_BINARY_DIR}/python so that `PYTHONPATH=build/python python3 -c "import
# foothold"` works; docs/PYTHON.md describes the API.

# FindPython takes the first python3 on PATH, which may be a private interpreter without NumPy
# (pyenv, a bare venv); prefer the system one (Debian: python3-dev, python3-numpy) unless the user
# names another with -DPython3_EXECUTABLE=...
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
      "Python interpreter the foothold module is built for")
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module NumPy)
if(NOT Python3_FOUND)
  message(WARNING "python: Python 3 with its headers and NumPy not found (Debian: python3-dev "
                  "python3-numpy); the foothold Python module is not built")
  return()
endif()
# Found after Python3, pybind11 uses that interpreter (its FindPython mode).
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(WARNING "python: pybind11 not found (Debian: pybind11-dev); the foothold Python "
                  "module is not built")
  return()
endif()
message(STATUS "python: module for ${Python3_EXECUTABLE} (${Python3_VERSION}), "
               "NumPy ${Python3_NumPy_VERSION}, pybind11 ${pybind11_VERSION}")

# NO_EXTRAS: no link-time optimisation (the static foothold libraries are not built with it).
pybind11_add_module(foothold_python MODULE NO_EXTRAS
  foothold_py.cc
  py_convert.cc
  py_robot.cc
  py_map.cc
  py_features.cc
  py_cost.cc
  py_select.cc
  py_learn.cc
  py_live.cc)
set_target_properties(foothold_python PROPERTIES
  OUTPUT_NAME foothold
  LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/python")
target_link_libraries(foothold_python PRIVATE
  foothold::base foothold::robot foothold::io foothold::perception foothold::planning
  foothold::learning nlohmann_json::nlohmann_json)
target_compile_definitions(foothold_python PRIVATE FOOTHOLD_VERSION="${PROJECT_VERSION}")
foothold_warnings(foothold_python)

# Install into the interpreter's site directory below CMAKE_INSTALL_PREFIX: Debian's
# lib/python3.X/dist-packages (on sys.path for /usr and /usr/local), site-packages elsewhere.
if(Python3_SITEARCH MATCHES "dist-packages")
  set(_foothold_site "dist-packages")
else()
  set(_foothold_site "site-packages")
endif()
set(FOOTHOLD_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${_foothold_site}" CACHE PATH
    "Folder (relative to CMAKE_INSTALL_PREFIX, or absolute) the Python module is installed to")
install(TARGETS foothold_python LIBRARY DESTINATION "${FOOTHOLD_PYTHON_INSTALL_DIR}")

if(FOOTHOLD_BUILD_TESTS)
  add_test(NAME python_module
    COMMAND "${Python3_EXECUTABLE}" -m unittest discover
            -s "${CMAKE_CURRENT_SOURCE_DIR}/test" -p "test_*.py" -v)
  set_tests_properties(python_module PROPERTIES
    TIMEOUT 300
    ENVIRONMENT
      "PYTHONPATH=$<TARGET_FILE_DIR:foothold_python>;PYTHONDONTWRITEBYTECODE=1;FOOTHOLD_CLI=$<TARGET_FILE:foothold>;FOOTHOLD_SHARED_DATA_DIR=${FOOTHOLD_SHARED_DATA_DIR}")
endif()
