#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/: clang, coverage + ASan + UBSan, only the libraries
# they read with) in build-fuzz/ and runs each for SECONDS (default 60) from its seed corpus
# (tests/fuzz/corpus/<target>/) with its dictionary (tests/fuzz/<target>.dict). A crash, leak,
# timeout (-timeout per input) or out-of-memory fails the target and its reproducer stays in
# build-fuzz/artifacts/<target>/ (replay: build-fuzz/tests/fuzz/fuzz_<target> FILE).
# Inputs that found new coverage collect in build-fuzz/corpus/<target>/ across runs.
# Ends with one line "fuzz.sh: N passed, N failed"; exits non-zero on any failure.
#   scripts/fuzz.sh [SECONDS] [TARGET...]      (docs/fuzzing.md)
#   FUZZ_BUILD_DIR overrides build-fuzz/, FUZZ_JOBS the build's -j (default nproc).
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
seconds=${1:-60}
shift $(($# > 0 ? 1 : 0))
all=(order_json plan_json http_request vmac_xml mesh_io cell_json plan_picture)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${all[@]}")
build=${FUZZ_BUILD_DIR:-build-fuzz}

# The largest input each target is given (bytes): a few times its largest seed; larger inputs
# only slow the search down (each parser's own bounds are unit-tested).
declare -A max_len=([order_json]=16384 [plan_json]=16384 [http_request]=16384
                    [vmac_xml]=16384 [mesh_io]=8192 [cell_json]=8192)

if ! command -v clang++ >/dev/null 2>&1; then
  echo "fuzz.sh: clang++ not found (scripts/deps.sh test installs clang and libfuzzer-14-dev)"
  echo "fuzz.sh: 0 passed, 1 failed"
  exit 1
fi
# -O1 without NDEBUG: assertions stay on; line tables for the sanitizers' stack traces.
if ! cmake -S . -B "$build" -DJAMPACKER_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ \
       -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -gline-tables-only" ||
   ! cmake --build "$build" -j"${FUZZ_JOBS:-$(nproc)}" --target fuzz_targets; then
  echo "fuzz.sh: building the fuzz targets failed"
  echo "fuzz.sh: 0 passed, 1 failed"
  exit 1
fi

passed=0
failed=0
for t in "${targets[@]}"; do
  bin="$build/tests/fuzz/fuzz_$t"
  if [ ! -x "$bin" ] || [ -z "${max_len[$t]:-}" ]; then
    echo "fuzz.sh: FAILED: no fuzz target '$t' (targets: ${all[*]})"
    failed=$((failed + 1))
    continue
  fi
  work="$build/corpus/$t"
  artifacts="$build/artifacts/$t"
  log="$build/fuzz-logs/$t.log"
  mkdir -p "$work" "$artifacts" "$(dirname "$log")"
  dict=()
  [ -f "tests/fuzz/$t.dict" ] && dict=(-dict="tests/fuzz/$t.dict")
  # New inputs go to the first corpus directory ($work); the seeds are only read.
  "$bin" -max_total_time="$seconds" -max_len="${max_len[$t]}" -timeout=25 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" "${dict[@]}" \
    "$work" "tests/fuzz/corpus/$t" >"$log" 2>&1
  rc=$?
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
