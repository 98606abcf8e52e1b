#!/usr/bin/env bash
# Before/after HTTP comparison in one session: runs bench/http_bench.sh in two checkouts
# alternately (A, B, A, B, ...), so both see the same machine noise. Compare ratios per round.
#   bench/http_ab.sh BEFORE_TREE AFTER_TREE [ROUNDS]     (env: WRK_DURATION, default 5s)
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 BEFORE_TREE AFTER_TREE [ROUNDS]" >&2; exit 2; }
before=$1
after=$2
rounds=${3:-2}
export WRK_DURATION=${WRK_DURATION:-5s}
for round in $(seq "$rounds"); do
  for tree in "$before" "$after"; do
    echo "=== round $round: $tree ($(git -C "$tree" rev-parse --short HEAD))"
    (cd "$tree" && bench/http_bench.sh 2>/dev/null)
  done
done
