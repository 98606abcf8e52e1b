# The service, one library per responsibility; each links only what it may use, so a forbidden
# include fails to link:
#   common/  log, env (clock, random, sleep), hex, decimal   (no project deps)
#   store/   job model, JobStore, SQLite, PostgreSQL and in-memory stores
#                                                 -> core(status), common, SQLite, libpq
#   worker/  worker pool, job runner          -> store, api
#   http/    Beast server, router, handlers    -> store, api, worker's monitor interface only,
#                                               OpenSSL (SHA-256)
#   cli/     pack, check, render, ... commands -> api (and so core), render, CLI11: no Beast, no SQLite
#   callback/ callback deliveries (Beast client) -> store, api, http's job document, OpenSSL
#   render/  plan pictures (isometric SVG, PNG): jampacker_render -> core, OpenCV only;
#            jp_render_plan (a plan document's bin as a scene) -> jampacker_render, api
#   serve/   `jampacker serve` wiring          -> http, store, worker, callback, cli (its flag parser)
function(jp_service_library name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  add_library(${name} STATIC ${srcs})
  target_link_libraries(${name} PUBLIC ${ARGN})
endfunction()

jp_service_library(jp_common common jp_core Threads::Threads)
jp_service_library(jp_store store jp_common SQLite::SQLite3 PkgConfig::PQ)
add_library(jp_worker_monitor INTERFACE)
target_include_directories(jp_worker_monitor INTERFACE ${PROJECT_SOURCE_DIR})
jp_service_library(jp_worker worker jp_store jp_api jp_worker_monitor)
add_library(jampacker_render STATIC render/painter_order.cpp render/render.cpp render/svg.cpp
            render/raster.cpp)
target_link_libraries(jampacker_render PUBLIC jp_core
                      PRIVATE ${JP_OPENCV_IMGCODECS} ${JP_OPENCV_LIBS})
target_include_directories(jampacker_render SYSTEM PRIVATE ${JP_OPENCV_INCLUDE})
add_library(jp_render_plan STATIC render/plan_scene.cpp)
target_link_libraries(jp_render_plan PUBLIC jampacker_render jp_api)
jp_service_library(jp_http http jp_render_plan jp_store jp_api jp_worker_monitor Boost::headers
                   OpenSSL::Crypto)
target_compile_definitions(jp_http PUBLIC BOOST_BEAST_USE_STD_STRING_VIEW)
jp_service_library(jp_cli cli jp_api jp_render_plan CLI11::CLI11)
jp_service_library(jp_callback callback jp_http jp_store jp_api Boost::headers OpenSSL::SSL
                   OpenSSL::Crypto)
jp_service_library(jp_serve serve jp_http jp_worker jp_store jp_cli jp_callback)

add_executable(jampacker main.cpp)
target_link_libraries(jampacker PRIVATE jp_cli jp_serve)
target_compile_definitions(jampacker PRIVATE JAMPACKER_VERSION="${PROJECT_VERSION}")

# /openapi.yaml is served from the binary: re-embed at every build (the output only changes, and
# only then recompiles, when openapi.yaml does).
set(JP_OPENAPI_CPP ${CMAKE_CURRENT_BINARY_DIR}/openapi_embed_data.cpp)
add_custom_target(jp_openapi_embed
  COMMAND ${CMAKE_COMMAND} -DIN=${PROJECT_SOURCE_DIR}/openapi.yaml -DOUT=${JP_OPENAPI_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/http/openapi_embed.cmake
  BYPRODUCTS ${JP_OPENAPI_CPP} VERBATIM)
target_sources(jp_http PRIVATE ${JP_OPENAPI_CPP})
add_dependencies(jp_http jp_openapi_embed)

# /viewer/: the browser viewer's files (web/), embedded likewise when Node.js is there.
include(${PROJECT_SOURCE_DIR}/web/viewer.cmake)
