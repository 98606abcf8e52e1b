# Fault tests: the real `jampacker serve` killed -9 under load 100 times, and its disk filled
# while it writes (docs/fuzzing.md "Faults"). Python like tests/e2e, whose harness they use;
# each module is one ctest, run alone (kill timing and disk space are not shared).
foreach(module kill9_cycles disk_full)
  add_test(NAME fault_${module}
    COMMAND ${JP_E2E_PYTHON} -m unittest -v test_${module}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(fault_${module} PROPERTIES
    ENVIRONMENT "JAMPACKER_BIN=$<TARGET_FILE:jampacker>;JAMPACKER_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONPATH=${PROJECT_SOURCE_DIR}/tests/e2e;PYTHONDONTWRITEBYTECODE=1"
    RUN_SERIAL TRUE TIMEOUT 600 LABELS faults)
endforeach()
