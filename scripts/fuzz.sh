#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/) in the sanitizer tree build-asan/
# (scripts/asan_tree.sh: clang, coverage + ASan + UBSan; the same tree as the ASan unit tests) and
# runs each for SECONDS (default 60) from its seed corpus (tests/fuzz/corpus/<target>/) with its
# dictionary (tests/fuzz/<target>.dict), FUZZ_PARALLEL (default nproc) targets at a time: each
# target is one process on one core. A crash, leak, timeout (-timeout per input) or
# out-of-memory fails the target and its reproducer stays in build-asan/artifacts/<target>/
# (replay: build-asan/tests/fuzz/fuzz_<target> FILE).
# Inputs that found new coverage collect in build-asan/corpus/<target>/ across runs.
# Ends with one line "fuzz.sh: N passed, N failed"; exits non-zero on any failure.
#   scripts/fuzz.sh [SECONDS] [TARGET...]      (docs/fuzzing.md)
#   FUZZ_BUILD_DIR overrides build-asan/, FUZZ_JOBS the build's -j (default nproc).
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
seconds=${1:-60}
shift $(($# > 0 ? 1 : 0))
all=(order_json plan_json http_request http_request_keys vmac_xml mesh_io cell_json plan_picture)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${all[@]}")
build=${FUZZ_BUILD_DIR:-build-asan}
parallel=${FUZZ_PARALLEL:-$(nproc)}

# The largest input each target is given (bytes): a few times its largest seed; larger inputs
# only slow the search down (each parser's own bounds are unit-tested).
declare -A max_len=([order_json]=16384 [plan_json]=16384 [http_request]=16384
                    [http_request_keys]=16384 [vmac_xml]=16384 [mesh_io]=8192 [cell_json]=8192
                    [plan_picture]=16384)
# A variant of another target reads that target's inputs: its dictionary, and its seeds beside
# the variant's own (the keys build holds the same fixture ids).
declare -A variant_of=([http_request_keys]=http_request)

scripts/asan_tree.sh "$build" "${FUZZ_JOBS:-$(nproc)}" fuzz_targets
case $? in
  0) ;;
  2) echo "fuzz.sh: 0 passed, 1 failed"; exit 1 ;;  # asan_tree.sh said clang++ is missing
  *) echo "fuzz.sh: building the fuzz targets failed"; echo "fuzz.sh: 0 passed, 1 failed"; exit 1 ;;
esac

# Runs target $1 and writes its exit code to its log's .rc.
run_target() {
  local t=$1 work="$build/corpus/$1" artifacts="$build/artifacts/$1" log="$build/fuzz-logs/$1.log"
  mkdir -p "$work" "$artifacts" "$(dirname "$log")"
  local base=${variant_of[$t]:-$t} dict=() seeds=("tests/fuzz/corpus/$t")
  [ -f "tests/fuzz/$base.dict" ] && dict=(-dict="tests/fuzz/$base.dict")
  [ "$base" = "$t" ] || seeds+=("tests/fuzz/corpus/$base")
  # New inputs go to the first corpus directory ($work); the seeds are only read.
  "$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -max_len="${max_len[$t]}" -timeout=25 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/" "${dict[@]}" \
    "$work" "${seeds[@]}" >"$log" 2>&1
  echo $? >"$log.rc"
}

passed=0
failed=0
runnable=()
for t in "${targets[@]}"; do
  if [ ! -x "$build/tests/fuzz/fuzz_$t" ] || [ -z "${max_len[$t]:-}" ]; then
    echo "fuzz.sh: FAILED: no fuzz target '$t' (targets: ${all[*]})"
    failed=$((failed + 1))
    continue
  fi
  runnable+=("$t")
  while [ "$(jobs -rp | wc -l)" -ge "$parallel" ]; do wait -n; done
  run_target "$t" &
done
wait

for t in "${runnable[@]}"; do
  log="$build/fuzz-logs/$t.log"
  rc=$(cat "$log.rc" 2>/dev/null || echo 1)
  runs=$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+).*/\1/p' "$log" | tail -n 1)
  speed=$(sed -nE 's/^stat::average_exec_per_sec: *([0-9]+).*/\1/p' "$log" | tail -n 1)
  cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$log" | tail -n 1)
  summary="$t: ${runs:-?} runs, ${speed:-?} exec/s, ${cov:-no coverage line}"
  if [ "$rc" -eq 0 ]; then
    echo "fuzz.sh: ok     $summary"
    passed=$((passed + 1))
  else
    echo "fuzz.sh: FAILED $summary (exit $rc; log $log)"
    grep -E '^==[0-9]+==ERROR|^SUMMARY|fuzz invariant broken|Test unit written' "$log" |
      head -n 8 | sed 's/^/    /'
    failed=$((failed + 1))
  fi
done
echo "fuzz.sh: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
