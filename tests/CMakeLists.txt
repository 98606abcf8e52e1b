include(GoogleTest)

# One gtest binary per top-level source folder; test files mirror the sources file for file
# (tests/core/check/checker_test.cpp <-> core/check/checker.cpp, ...).
function(jp_test_binary name dir)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
  if(srcs)
    add_executable(${name} ${srcs})
    target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
    # Tests build model structs with partial aggregate initializers on purpose.
    target_compile_options(${name} PRIVATE -Wno-missing-field-initializers)
    target_compile_definitions(${name} PRIVATE
      JP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" JP_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endfunction()

jp_test_binary(core_tests core jp_core)
jp_test_binary(sim_tests sim jp_sim)
jp_test_binary(api_tests api jp_api)
jp_test_binary(executor_tests executor jp_executor ${orocos_kdl_LIBRARIES})
if(TARGET executor_tests)
  target_include_directories(executor_tests SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
endif()
jp_test_binary(service_tests service jp_serve jp_http jp_worker jp_store jp_cli)
# The picture tests decode the PNGs they get (cv::imdecode).
target_link_libraries(service_tests PRIVATE ${JP_OPENCV_IMGCODECS} ${JP_OPENCV_LIBS})
target_include_directories(service_tests SYSTEM PRIVATE ${JP_OPENCV_INCLUDE})

# Command-line and end-to-end tests drive the real `jampacker` binary (see tests/*/CMakeLists.txt).
file(GLOB JP_TEST_SUBDIRS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(f ${JP_TEST_SUBDIRS})
  get_filename_component(d ${f} DIRECTORY)
  add_subdirectory(${d})
endforeach()

# api_tests checks an execution's segments, as streamed (JSON and back), with the motion tests'
# independent trajectory checker.
if(TARGET api_tests)
  target_sources(api_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/executor/motion/trajectory_checker.cpp)
  target_link_libraries(api_tests PRIVATE PkgConfig::FCL)
endif()
