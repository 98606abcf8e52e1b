#!/usr/bin/env bash
# Lints openapi.yaml with the pinned linters. Run by ctest (tests/openapi/CMakeLists.txt):
#   lint.sh install WORK_DIR          npm ci of package-lock.json into WORK_DIR
#   lint.sh redocly|spectral WORK_DIR run one linter on SOURCE_DIR/openapi.yaml
#   lint.sh engines WORK_DIR          every installed package supports Debian 12's Node and npm
# Exits 77 (ctest: skipped) only when npm is not installed.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
spec="$here/../../openapi.yaml"
mode=${1:?mode}
work=${2:?work dir}

if ! command -v npm >/dev/null 2>&1; then
  echo "SKIP: npm is not installed (scripts/deps.sh test installs it); openapi.yaml was not linted"
  exit 77
fi
export REDOCLY_TELEMETRY=off REDOCLY_SUPPRESS_UPDATE_NOTICE=true SCARF_ANALYTICS=false
export npm_config_update_notifier=false npm_config_fund=false npm_config_audit=false

case "$mode" in
  install)
    mkdir -p "$work"
    cp "$here/package.json" "$here/package-lock.json" "$work/"
    cd "$work" && npm ci --prefer-offline
    ;;
  redocly)
    "$work/node_modules/.bin/redocly" lint --config "$here/redocly.yaml" "$spec"
    ;;
  engines)
    # Debian 12 (bookworm) ships nodejs 18.20 and npm 9.2, which scripts/deps.sh installs.
    node "$here/engines.js" "$work/node_modules" 18.20.4 9.2.0
    ;;
  spectral)
    "$work/node_modules/.bin/spectral" lint --ruleset "$here/.spectral.yaml" --fail-severity=warn "$spec"
    ;;
  *) echo "unknown mode $mode" >&2; exit 2 ;;
esac
