# Pure packing library: plain data in, plain data out; no I/O or JSON. Folders by concern:
# model/ (instance, solution, geometry, status), space/ (free space, bin contents, support),
# planners/<name>/, check/ (checker, sequence), stability/ (load path, equilibrium LP); optimize and run control at the top.
file(GLOB_RECURSE JP_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(jp_core STATIC ${JP_CORE_SOURCES})
target_include_directories(jp_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(jp_core PUBLIC Threads::Threads)  # only for Params::threads > 1
# CLP solves the equilibrium LPs; Boost.Geometry (header-only) the contact hulls.
target_link_libraries(jp_core PRIVATE PkgConfig::CLP Boost::headers)
# Eigen (header-only) holds the heightmap planner's integer grids.
target_link_libraries(jp_core PUBLIC Eigen3::Eigen)
# CGAL (header-only, with GMP/MPFR): convex hulls and inside tests of irregular items, in
# core/shape/resting.cpp and core/shape/mesh_inside.cpp only.
target_link_libraries(jp_core PRIVATE CGAL::CGAL)
