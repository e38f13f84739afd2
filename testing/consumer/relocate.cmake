# The relocation part of run_consumer.cmake (RELOCATE=ON): moving the installed prefix, and the
# installed program and Python module run from the moved prefix.

# Moves PREFIX to <temporary folder>/foothold_relocated_<random>/prefix, outside the build and the
# source tree, and checks what the prefix holds of the label page; sets PREFIX, WORK_DIR (the
# consumer's build folder) and RUN_DIR (where every program runs) in the caller.
macro(relocate_prefix)
  set(_tmp "$ENV{TMPDIR}")
  if(NOT _tmp)
    set(_tmp "/tmp")
  endif()
  string(RANDOM LENGTH 10 _suffix)
  set(RUN_DIR "${_tmp}/foothold_relocated_${_suffix}")
  file(MAKE_DIRECTORY "${RUN_DIR}")
  file(RENAME "${PREFIX}" "${RUN_DIR}/prefix")
  set(PREFIX "${RUN_DIR}/prefix")
  set(WORK_DIR "${RUN_DIR}/build")
  check_installed_web()
endmacro()

# The label page's files: the page and the three files of three.js it loads, not web/node_modules.
function(check_installed_web)
  set(web "${PREFIX}/share/foothold/web")
  if(NOT EXISTS "${web}/page/index.html")
    return()  # built without the label page
  endif()
  file(GLOB_RECURSE modules RELATIVE "${web}/node_modules" "${web}/node_modules/*")
  foreach(file IN LISTS modules)
    if(NOT file MATCHES "^three/(build/three\\.(module|core)\\.js|examples/jsm/controls/OrbitControls\\.js|LICENSE|package\\.json)$")
      message(FATAL_ERROR "consumer: the install copied ${web}/node_modules/${file}, which the "
                          "label page does not load")
    endif()
  endforeach()
endfunction()

# Fails unless `text` (what `what` printed) contains `part`.
function(require_text what text part)
  string(FIND "${text}" "${part}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "consumer: ${what} printed\n${text}\nwhich lacks '${part}'")
  endif()
endfunction()

# The installed `foothold` and Python module, run from RUN_DIR: their shipped data is the moved
# prefix's. Needs flat.map, written by the consumer.
function(check_relocated_programs)
  set(share "${PREFIX}/share/foothold")
  set(cli "${PREFIX}/bin/foothold")
  run("${cli} --version" "${cli}" --version)
  set(version "${run_output}")
  require_text("foothold --version" "${version}" "program: ${cli}\n")
  require_text("foothold --version" "${version}" "robots: ${share}/robots\n")
  require_text("foothold --version" "${version}" "default weights: ${share}/weights/default.json")
  run("installed foothold select" "${cli}" select flat.map --center 1,1 --heading 0 --robot go1
      --weights default --json)
  string(JSON chosen GET "${run_output}" legs LB chosen)
  if(chosen STREQUAL "null")
    message(FATAL_ERROR "consumer: the installed foothold chose nothing for LB:\n${run_output}")
  endif()
  if(PYTHON)
    file(GLOB site LIST_DIRECTORIES true "${PREFIX}/lib/python3*/*-packages")
    # Lines, not ";": a semicolon would split the argument into a CMake list.
    string(CONCAT code "import foothold\nprint(foothold.RobotModel.load('go1').kinematics_source)\n"
                       "print(foothold.CostWeights.preset('default').features)")
    run("installed Python module" "${CMAKE_COMMAND}" -E env "PYTHONPATH=${site}"
        "${PYTHON}" -c "${code}")
    require_text("the installed Python module" "${run_output}"
                 "the URDF '${share}/robots/go1.urdf'\nextended\n")
  endif()
endfunction()
