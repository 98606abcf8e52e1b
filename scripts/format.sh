#!/usr/bin/env bash
# The C++ style check (.clang-format, Debian's clang-format 14) over every tracked .cpp and .h.
#   scripts/format.sh --check   lists the files that differ, exits 1 if any (CI, scripts/test.sh)
#   scripts/format.sh --fix     rewrites them in place
# CLANG_FORMAT overrides the binary (default: clang-format).
set -euo pipefail
cd "$(dirname "$0")/.."
clang_format=${CLANG_FORMAT:-clang-format}
command -v "$clang_format" >/dev/null || { echo "format.sh: $clang_format not found" >&2; exit 2; }
mapfile -t files < <(git ls-files '*.cpp' '*.h')
[ ${#files[@]} -gt 0 ] || { echo "format.sh: no C++ files tracked" >&2; exit 2; }

case "${1:-}" in
  --fix)
    "$clang_format" -i --style=file "${files[@]}"
    echo "format.sh: formatted ${#files[@]} files"
    ;;
  --check)
    bad=()
    for f in "${files[@]}"; do
      "$clang_format" --dry-run -Werror --style=file "$f" >/dev/null 2>&1 || bad+=("$f")
    done
    if [ ${#bad[@]} -gt 0 ]; then
      printf 'format.sh: not formatted: %s\n' "${bad[@]}"
      echo "format.sh: ${#bad[@]} of ${#files[@]} files differ; run scripts/format.sh --fix"
      exit 1
    fi
    echo "format.sh: all ${#files[@]} files formatted"
    ;;
  *) echo "usage: $0 --check|--fix" >&2; exit 2 ;;
esac
