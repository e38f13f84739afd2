# The human expert's label page (Section 5.1, docs/LABEL.md): a local web server (cpp-httplib)
# over a labelling session, and a 3D page drawn with three.js installed by npm (web/).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)

set(FOOTHOLD_WEB_DIR "${PROJECT_SOURCE_DIR}/web")
set(FOOTHOLD_THREE_DIR "${FOOTHOLD_WEB_DIR}/node_modules/three")
if(EXISTS "${FOOTHOLD_THREE_DIR}/build/three.module.js" AND
   EXISTS "${FOOTHOLD_THREE_DIR}/examples/jsm/controls/OrbitControls.js")
  file(READ "${FOOTHOLD_THREE_DIR}/package.json" three_package)
  string(JSON three_version ERROR_VARIABLE three_error GET "${three_package}" version)
  message(STATUS "label: three.js ${three_version} found in ${FOOTHOLD_THREE_DIR}")
else()
  message(WARNING "label: three.js not found in ${FOOTHOLD_THREE_DIR}; `foothold label` will "
                  "refuse to start until scripts/setup.sh has run `npm install` in web/")
endif()

foothold_add_library(label
  SOURCES label_session.cc group_view.cc label_api.cc label_training.cc label_guard.cc
          label_server.cc
  DEPS foothold::learning foothold::planning foothold::perception foothold::robot
       nlohmann_json::nlohmann_json
  PRIVATE_DEPS PkgConfig::CPP_HTTPLIB Threads::Threads)
# The build tree's programs serve web/; an installed one share/foothold/web, found at run time
# (shipped_data.h).
target_compile_definitions(foothold_label PRIVATE FOOTHOLD_WEB_DIR="${FOOTHOLD_WEB_DIR}")
# `cmake --install` copies the page and the three files of three.js it loads (the module, the core
# it imports since three 0.171, OrbitControls) with three's licence: about 2 MB, not the 17 MB of
# web/node_modules (playwright-core is for the page test only).
set(web_share "${CMAKE_INSTALL_DATADIR}/foothold/web")
install(DIRECTORY "${FOOTHOLD_WEB_DIR}/page" DESTINATION "${web_share}")
if(EXISTS "${FOOTHOLD_THREE_DIR}/build/three.module.js")
  set(three_share "${web_share}/node_modules/three")
  install(FILES "${FOOTHOLD_THREE_DIR}/build/three.module.js" DESTINATION "${three_share}/build")
  if(EXISTS "${FOOTHOLD_THREE_DIR}/build/three.core.js")
    install(FILES "${FOOTHOLD_THREE_DIR}/build/three.core.js" DESTINATION "${three_share}/build")
  endif()
  install(FILES "${FOOTHOLD_THREE_DIR}/examples/jsm/controls/OrbitControls.js"
          DESTINATION "${three_share}/examples/jsm/controls")
  install(FILES "${FOOTHOLD_THREE_DIR}/LICENSE" "${FOOTHOLD_THREE_DIR}/package.json"
          DESTINATION "${three_share}")
endif()

if(FOOTHOLD_BUILD_TESTS)
  foothold_add_test(label_test
    SOURCES test/label_session_test.cc test/label_api_test.cc test/label_guard_test.cc
            test/label_server_test.cc
    DEPS foothold::label foothold::terrain foothold::perception PkgConfig::CPP_HTTPLIB)

  # Writes the small analytic map the page test labels on.
  add_executable(label_make_test_map test/make_test_map.cc)
  target_link_libraries(label_make_test_map PRIVATE foothold::terrain foothold::perception)
  target_include_directories(label_make_test_map PRIVATE ${PROJECT_SOURCE_DIR}/testing)
  foothold_warnings(label_make_test_map)

  # The page in a real browser: Debian's Chromium driven by playwright-core (web/test/).
  find_program(FOOTHOLD_NODE node)
  find_program(FOOTHOLD_CHROMIUM NAMES chromium chromium-browser)
  set(playwright "${FOOTHOLD_WEB_DIR}/node_modules/playwright-core/package.json")
  if(FOOTHOLD_NODE AND FOOTHOLD_CHROMIUM AND EXISTS "${playwright}" AND
     EXISTS "${FOOTHOLD_THREE_DIR}/build/three.module.js")
    add_test(NAME label_page_browser
      COMMAND "${FOOTHOLD_NODE}" "${FOOTHOLD_WEB_DIR}/test/label_page_test.mjs"
              --cli "$<TARGET_FILE:foothold>"
              --make-map "$<TARGET_FILE:label_make_test_map>"
              --chromium "${FOOTHOLD_CHROMIUM}"
              --work "${CMAKE_CURRENT_BINARY_DIR}/page_test")
    set_tests_properties(label_page_browser PROPERTIES TIMEOUT 180)
    # The same page with Go1 from its URDF: the legs are the URDF's collision shapes.
    add_test(NAME label_page_browser_go1
      COMMAND "${FOOTHOLD_NODE}" "${FOOTHOLD_WEB_DIR}/test/label_page_test.mjs"
              --cli "$<TARGET_FILE:foothold>"
              --make-map "$<TARGET_FILE:label_make_test_map>"
              --chromium "${FOOTHOLD_CHROMIUM}"
              --work "${CMAKE_CURRENT_BINARY_DIR}/page_test_go1" --robot go1)
    set_tests_properties(label_page_browser_go1 PROPERTIES TIMEOUT 180)
    message(STATUS "label: browser test label_page_browser registered (${FOOTHOLD_CHROMIUM})")
  else()
    set(missing "")
    if(NOT FOOTHOLD_NODE)
      list(APPEND missing "node")
    endif()
    if(NOT FOOTHOLD_CHROMIUM)
      list(APPEND missing "chromium")
    endif()
    if(NOT EXISTS "${playwright}")
      list(APPEND missing "web/node_modules/playwright-core")
    endif()
    if(NOT EXISTS "${FOOTHOLD_THREE_DIR}/build/three.module.js")
      list(APPEND missing "web/node_modules/three")
    endif()
    string(REPLACE ";" ", " missing "${missing}")
    message(STATUS "label: browser test label_page_browser NOT registered: missing ${missing} "
                   "(run scripts/setup.sh)")
  endif()
endif()
