# HTTP front door, job store, queue and workers; and the `jampacker` executable (CLI + serve).
file(GLOB JP_SERVICE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM JP_SERVICE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(jp_service STATIC ${JP_SERVICE_SOURCES})
target_link_libraries(jp_service PUBLIC jp_api Boost::headers SQLite::SQLite3 Threads::Threads)
target_compile_definitions(jp_service PUBLIC BOOST_BEAST_USE_STD_STRING_VIEW)

add_executable(jampacker main.cpp)
target_link_libraries(jampacker PRIVATE jp_service)
target_compile_definitions(jampacker PRIVATE JAMPACKER_VERSION="${PROJECT_VERSION}")

# /openapi.yaml is served from the binary: re-embed at every build (the output only changes, and
# only then recompiles, when openapi.yaml does).
set(JP_OPENAPI_CPP ${CMAKE_CURRENT_BINARY_DIR}/openapi_embed_data.cpp)
add_custom_target(jp_openapi_embed
  COMMAND ${CMAKE_COMMAND} -DIN=${PROJECT_SOURCE_DIR}/openapi.yaml -DOUT=${JP_OPENAPI_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/openapi_embed.cmake
  BYPRODUCTS ${JP_OPENAPI_CPP} VERBATIM)
target_sources(jp_service PRIVATE ${JP_OPENAPI_CPP})
add_dependencies(jp_service jp_openapi_embed)
