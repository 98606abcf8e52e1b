# End-to-end tests: Python (Debian's /usr/bin/python3 with python3-jsonschema and python3-yaml,
# installed by scripts/deps.sh test) against the real `jampacker serve`. Each module is one ctest,
# run alone so that the 2 cores are not shared with other tests while timing matters.
set(JP_E2E_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with jsonschema and yaml for tests/e2e")

foreach(module openapi_examples flows hostile crash concurrency shutdown connections protocol
               replicas stability vmac sessions executor keys pg_replicas callbacks render container quality)
  add_test(NAME e2e_${module}
    COMMAND ${JP_E2E_PYTHON} -m unittest -v test_${module}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(e2e_${module} PROPERTIES
    ENVIRONMENT "JAMPACKER_BIN=$<TARGET_FILE:jampacker>;JAMPACKER_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1"
    RUN_SERIAL TRUE TIMEOUT 300 LABELS e2e)
endforeach()
# Without JP_TEST_POSTGRES_URL (scripts/pg.sh) the PostgreSQL replica test skips: say so.
set_tests_properties(e2e_pg_replicas PROPERTIES SKIP_REGULAR_EXPRESSION "OK \\(skipped=")
