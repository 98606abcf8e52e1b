# libFuzzer targets, one file per input the service reads from outside (docs/fuzzing.md), built
# only with -DJAMPACKER_FUZZ=ON in their own tree (scripts/fuzz.sh: build-fuzz/). Each links
# just the libraries it reads with; `fuzz_targets` builds them all and nothing else.
if(NOT JAMPACKER_FUZZ)
  return()
endif()

set(JP_FUZZ_TARGETS "")
function(jp_fuzz_target name)
  add_executable(fuzz_${name} ${name}_fuzz.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE JP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(JP_FUZZ_TARGETS ${JP_FUZZ_TARGETS} fuzz_${name} PARENT_SCOPE)
endfunction()

jp_fuzz_target(order_json jp_api)
jp_fuzz_target(plan_json jp_api)
jp_fuzz_target(vmac_xml jp_api)
jp_fuzz_target(mesh_io jp_api)
jp_fuzz_target(cell_json jp_api)
jp_fuzz_target(http_request jp_http jp_store)
jp_fuzz_target(plan_picture jp_render_plan)
add_custom_target(fuzz_targets DEPENDS ${JP_FUZZ_TARGETS})
