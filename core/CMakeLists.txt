# Pure packing library: plain data in, plain data out; no I/O, threads or JSON.
file(GLOB JP_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(jp_core STATIC ${JP_CORE_SOURCES})
target_include_directories(jp_core PUBLIC ${PROJECT_SOURCE_DIR})
