# Rigid-body settle/shake simulation of a plan with Bullet Physics (double precision). Bullet's
# headers stay inside sim/*.cpp; the public header holds plain structs.
file(GLOB JP_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(jp_sim STATIC ${JP_SIM_SOURCES})
target_include_directories(jp_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(jp_sim PUBLIC jp_core PRIVATE PkgConfig::BULLET)
