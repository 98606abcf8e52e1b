# The browser viewer (web/, served at /viewer/ by service/http/handlers_viewer.cpp), embedded in
# the binary like openapi.yaml. Included from service/CMakeLists.txt after jp_http exists.
#   JP_VIEWER=AUTO (default): with node and npm, `npm ci` of web/package-lock.json into the build
#     directory (only when the lock changes; --prefer-offline, so a warm npm cache needs no
#     network), esbuild bundles web/src with three.js (web/build.mjs), the output is embedded.
#     Without node or npm: a warning, and the binary answers /viewer/ with 404 problem+json.
#   JP_VIEWER=ON: as AUTO, but no node or npm is a configure error. OFF: never built.
set(JP_VIEWER AUTO CACHE STRING "Build the /viewer/ bundle into the binary: AUTO, ON or OFF")
set(JP_VIEWER_CPP ${CMAKE_CURRENT_BINARY_DIR}/viewer_embed_data.cpp)
set(JP_WEB ${PROJECT_SOURCE_DIR}/web)
set(JP_WEB_WORK ${CMAKE_BINARY_DIR}/web)
find_program(JP_NODE node)
find_program(JP_NPM npm)

set(jp_viewer_build OFF)
if(NOT JP_VIEWER STREQUAL "OFF")
  if(JP_NODE AND JP_NPM)
    set(jp_viewer_build ON)
  elseif(JP_VIEWER STREQUAL "ON")
    message(FATAL_ERROR "JP_VIEWER=ON needs node and npm (scripts/deps.sh test installs them)")
  else()
    message(WARNING "node or npm not found: the binary is built without the /viewer/ page")
  endif()
endif()

if(jp_viewer_build)
  # npm writes node_modules/.package-lock.json on every install: the stamp of this step.
  file(MAKE_DIRECTORY ${JP_WEB_WORK})
  add_custom_command(
    OUTPUT ${JP_WEB_WORK}/node_modules/.package-lock.json
    COMMAND ${CMAKE_COMMAND} -E copy ${JP_WEB}/package.json ${JP_WEB}/package-lock.json ${JP_WEB_WORK}
    COMMAND ${JP_NPM} ci --prefer-offline --no-audit --no-fund --loglevel=error
    WORKING_DIRECTORY ${JP_WEB_WORK}
    DEPENDS ${JP_WEB}/package.json ${JP_WEB}/package-lock.json
    COMMENT "npm ci (web/package-lock.json)" VERBATIM)
  file(GLOB jp_viewer_sources CONFIGURE_DEPENDS ${JP_WEB}/src/*)
  add_custom_command(
    OUTPUT ${JP_WEB_WORK}/dist/index.html
    COMMAND ${JP_NODE} ${JP_WEB}/build.mjs ${JP_WEB_WORK}/dist ${JP_WEB_WORK}/node_modules
    DEPENDS ${JP_WEB_WORK}/node_modules/.package-lock.json ${JP_WEB}/build.mjs ${jp_viewer_sources}
    COMMENT "Bundling the viewer (web/build.mjs)" VERBATIM)
  add_custom_command(
    OUTPUT ${JP_VIEWER_CPP}
    COMMAND ${CMAKE_COMMAND} -DDIR=${JP_WEB_WORK}/dist -DOUT=${JP_VIEWER_CPP} -P ${JP_WEB}/embed.cmake
    DEPENDS ${JP_WEB_WORK}/dist/index.html ${JP_WEB}/embed.cmake VERBATIM)
else()
  add_custom_command(
    OUTPUT ${JP_VIEWER_CPP}
    COMMAND ${CMAKE_COMMAND} -DOUT=${JP_VIEWER_CPP} -P ${JP_WEB}/embed.cmake
    DEPENDS ${JP_WEB}/embed.cmake VERBATIM)
endif()
target_sources(jp_http PRIVATE ${JP_VIEWER_CPP})
