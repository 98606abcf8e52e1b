# Benchmarks are programs that print tables (see docs/benchmarks.md), not tests.
file(GLOB JP_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${JP_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE jp_api)
  target_compile_definitions(${name} PRIVATE JP_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
endforeach()
# The store benchmark measures the service's job store, so it needs the service library.
if(TARGET store_bench)
  target_link_libraries(store_bench PRIVATE jp_store)
endif()
# The stability benchmark simulates its plans (Bullet), so it needs the simulation library.
if(TARGET stability_bench)
  # ... and the service's allocator settings, so its costs are the service's.
  target_link_libraries(stability_bench PRIVATE jp_sim jp_common)
endif()
# The IK benchmark measures the executor's kinematics.
if(TARGET ik_bench)
  target_link_libraries(ik_bench PRIVATE jp_executor)
endif()
