# Spectral lint settings for the top-level openapi.yaml (run by ctest: openapi_lint_spectral).
extends: spectral:oas
rules:
  # responses/MethodNotAllowed (with headers/Allow) answers methods a path does not have; OpenAPI
  # cannot attach a response to an operation that does not exist, so nothing references it.
  oas3-unused-component: off
