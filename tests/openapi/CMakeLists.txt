# openapi.yaml must lint clean with both pinned linters (package-lock.json): npm ci once, then
# each linter as its own test. Skipped (exit 77) only where npm is absent.
set(JP_OPENAPI_WORK ${CMAKE_CURRENT_BINARY_DIR}/npm)
set(JP_OPENAPI_LINT ${CMAKE_CURRENT_SOURCE_DIR}/lint.sh)

add_test(NAME openapi_npm_ci COMMAND ${JP_OPENAPI_LINT} install ${JP_OPENAPI_WORK})
set_tests_properties(openapi_npm_ci PROPERTIES
  FIXTURES_SETUP openapi_npm SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS openapi)

# Debian 12's nodejs is 18.20 and its npm 9.2 (scripts/deps.sh): every pinned package, transitive
# ones included, must declare engines that admit them (npm would warn EBADENGINE otherwise).
foreach(linter redocly spectral engines)
  add_test(NAME openapi_lint_${linter} COMMAND ${JP_OPENAPI_LINT} ${linter} ${JP_OPENAPI_WORK})
  set_tests_properties(openapi_lint_${linter} PROPERTIES
    FIXTURES_REQUIRED openapi_npm SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS openapi)
endforeach()
