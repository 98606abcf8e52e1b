# JSON <-> model mapping and validation.
file(GLOB JP_API_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(jp_api STATIC ${JP_API_SOURCES})
target_link_libraries(jp_api PUBLIC jp_core nlohmann_json::nlohmann_json)
# The physics verdict (options.simulate); Bullet stays private to jp_sim.
target_link_libraries(jp_api PUBLIC jp_sim)
