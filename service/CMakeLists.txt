# HTTP front door, job store, queue and workers; and the `jampacker` executable (CLI + serve).
file(GLOB JP_SERVICE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM JP_SERVICE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(jp_service STATIC ${JP_SERVICE_SOURCES})
target_link_libraries(jp_service PUBLIC jp_api Boost::headers SQLite::SQLite3 Threads::Threads)
target_compile_definitions(jp_service PUBLIC BOOST_BEAST_USE_STD_STRING_VIEW)

add_executable(jampacker main.cpp)
target_link_libraries(jampacker PRIVATE jp_service)
