# The robot executor: a plan in, joint trajectories and FRM events out. Depends on core only;
# Eigen for kinematics, FCL for collisions, OMPL for sampling-based planning, OpenCV for the
# simulated perception. FCL, OMPL and OpenCV headers stay inside the .cpp files that need them.
file(GLOB_RECURSE JP_EXECUTOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(jp_executor STATIC ${JP_EXECUTOR_SOURCES})
target_include_directories(jp_executor PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(jp_executor PUBLIC jp_core Eigen3::Eigen
                      PRIVATE PkgConfig::FCL ${JP_OMPL_LIB} ${JP_OPENCV_LIBS})
target_include_directories(jp_executor SYSTEM PRIVATE ${JP_OMPL_INCLUDE} ${JP_OPENCV_INCLUDE})
