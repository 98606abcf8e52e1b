# libFuzzer targets, one file per input the service reads from outside (docs/fuzzing.md), built
# only with -DJAMPACKER_FUZZ=ON (scripts/asan_tree.sh: build-asan/, beside the ASan unit tests).
# Each links just the libraries it reads with; `fuzz_targets` builds them all.
if(NOT JAMPACKER_FUZZ)
  return()
endif()

set(JP_FUZZ_TARGETS "")
# jp_fuzz_target(name [SOURCE file] [DEFINE macro] libraries...): SOURCE defaults to
# <name>_fuzz.cpp; DEFINE builds a variant of another target's source.
function(jp_fuzz_target name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "SOURCE;DEFINE" "")
  if(NOT arg_SOURCE)
    set(arg_SOURCE ${name}_fuzz.cpp)
  endif()
  add_executable(fuzz_${name} ${arg_SOURCE})
  target_link_libraries(fuzz_${name} PRIVATE ${arg_UNPARSED_ARGUMENTS})
  if(arg_DEFINE)
    target_compile_definitions(fuzz_${name} PRIVATE ${arg_DEFINE})
  endif()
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
# The same request path as `serve --require-keys` (API keys, tenants, rate limit).
jp_fuzz_target(http_request_keys SOURCE http_request_fuzz.cpp DEFINE JP_FUZZ_KEYS jp_http jp_store)
add_custom_target(fuzz_targets DEPENDS ${JP_FUZZ_TARGETS})
