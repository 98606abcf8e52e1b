# The viewer (web/, /viewer/) in a real browser: Debian's chromium driven by playwright-core
# (pinned in package-lock.json) against the real server (viewer_test.mjs), and the viewer's pure
# functions under node's test runner (plan_test.mjs, arm_test.mjs). npm ci once (a fixture);
# the browser test is skipped (exit 77) only when chromium cannot start, or when npm is absent.
set(JP_WEB_TEST_WORK ${CMAKE_CURRENT_BINARY_DIR}/npm)
find_program(JP_WEB_TEST_NODE node)
find_program(JP_WEB_TEST_NPM npm)
if(NOT JP_WEB_TEST_NODE OR NOT JP_WEB_TEST_NPM)
  add_test(NAME web_viewer COMMAND ${CMAKE_COMMAND} -E echo
           "SKIP: node or npm is not installed (scripts/deps.sh test installs them)")
  set_tests_properties(web_viewer PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP:" LABELS web)
  return()
endif()

add_test(NAME web_npm_ci
  COMMAND ${CMAKE_COMMAND} -E chdir ${JP_WEB_TEST_WORK} ${JP_WEB_TEST_NPM} ci --prefer-offline
          --no-audit --no-fund --loglevel=error)
file(MAKE_DIRECTORY ${JP_WEB_TEST_WORK})
file(COPY ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
     DESTINATION ${JP_WEB_TEST_WORK})
# A changed pin re-runs this copy.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json)
set_tests_properties(web_npm_ci PROPERTIES FIXTURES_SETUP web_npm TIMEOUT 600 LABELS web)

add_test(NAME web_unit
  COMMAND ${JP_WEB_TEST_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/plan_test.mjs
          ${CMAKE_CURRENT_SOURCE_DIR}/arm_test.mjs)
set_tests_properties(web_unit PROPERTIES TIMEOUT 120 LABELS web)

# Chromium with software GL takes both cores for a while: alone, so that no other test's
# deadline is spent waiting for it.
add_test(NAME web_viewer COMMAND ${JP_WEB_TEST_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer_test.mjs)
set_tests_properties(web_viewer PROPERTIES
  ENVIRONMENT "JAMPACKER_BIN=$<TARGET_FILE:jampacker>;JAMPACKER_SOURCE_DIR=${PROJECT_SOURCE_DIR};JP_WEB_TEST_MODULES=${JP_WEB_TEST_WORK}/node_modules;JP_WEB_TEST_OUT=${CMAKE_CURRENT_BINARY_DIR}/out"
  FIXTURES_REQUIRED web_npm SKIP_RETURN_CODE 77 RUN_SERIAL TRUE TIMEOUT 600 LABELS web)
