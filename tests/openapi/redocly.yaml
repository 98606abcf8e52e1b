# Redocly CLI lint settings for the top-level openapi.yaml (run by ctest: openapi_lint_redocly).
extends:
  - recommended-strict
rules:
  # /healthz, /readyz, /metrics and /openapi.yaml take no input, so they have no client error.
  operation-4xx-response: off
  # responses/MethodNotAllowed (with headers/Allow) answers methods a path does not have; OpenAPI
  # cannot attach a response to an operation that does not exist, so nothing references it.
  no-unused-components: off
