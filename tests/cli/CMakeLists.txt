# Command-line tests: a gtest binary that runs the real `jampacker` executable.
add_executable(cli_tests cli_test.cpp)
target_link_libraries(cli_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json jp_core)
target_compile_definitions(cli_tests PRIVATE
  JAMPACKER_BIN="$<TARGET_FILE:jampacker>" JP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_tests jampacker)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS cli)
