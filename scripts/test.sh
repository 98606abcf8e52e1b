#!/usr/bin/env bash
# Everything CI checks: the C++ style (scripts/format.sh --check, one counted check), the Release
# build with every ctest (unit, CLI, end-to-end, OpenAPI lint) in build/, then the unit tests
# again under AddressSanitizer + UBSan and the fuzz targets (scripts/fuzz.sh), both from one clang
# tree build-asan/ (scripts/asan_tree.sh), then the container image (scripts/image.sh).
# Ends with one line "test.sh: N passed, N failed"; exits non-zero on any failure.
# BUILD_DIR / ASAN_BUILD_DIR override the two build trees (default build/ and build-asan/).
# TEST_STAGES runs only the named stages, comma-separated, from format,release,asan,fuzz,image
# (default all; e.g. TEST_STAGES=asan,fuzz); every stage left out says so.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
jobs=$(nproc)
build=${BUILD_DIR:-build}
asan=${ASAN_BUILD_DIR:-build-asan}
all_stages=format,release,asan,fuzz,image
stages=${TEST_STAGES:-$all_stages}
passed=0
failed=0
problems=()
log_dir=$(mktemp -d)

fail_stage() { problems+=("$1"); failed=$((failed + 1)); }
# True when stage $1 is selected; an unknown name in TEST_STAGES fails the run below.
selected() { [[ ",$stages," == *",$1,"* ]]; }
skipped() { echo "test.sh: stage $1 skipped: not in TEST_STAGES=$stages"; }
stage_time() { echo "test.sh: stage $1 took $((SECONDS - $2)) s"; }

for s in ${stages//,/ }; do
  [[ ",$all_stages," == *",$s,"* ]] || fail_stage "TEST_STAGES names no stage '$s' (stages: $all_stages)"
done

scripts/deps.sh test || { echo "test.sh: installing test dependencies failed"; exit 1; }

# A throwaway PostgreSQL for the whole run (scripts/pg.sh sets JP_TEST_POSTGRES_URL), so the
# PostgreSQL store suites (Release and ASan) and the two-replica e2e tests run instead of
# skipping; stopped and removed on exit. Only the Release and ASan stages use it.
if selected release || selected asan; then
  if pg_env=$(scripts/pg.sh start); then
    eval "$pg_env"
    trap 'scripts/pg.sh stop "$JP_PG_DIR"' EXIT
  else
    fail_stage "scripts/pg.sh could not start PostgreSQL (its tests were skipped)"
  fi
fi

# 0. Style: every tracked .cpp/.h as .clang-format says (one check, counted like a test).
if ! selected format; then
  skipped format
elif scripts/format.sh --check; then
  passed=$((passed + 1))
else
  fail_stage "format (scripts/format.sh --check; scripts/format.sh --fix rewrites)"
fi

# 1. Release build and all ctests.
start=$SECONDS
if ! selected release; then
  skipped release
elif cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release && cmake --build "$build" -j"$jobs"; then
  ctest --test-dir "$build" --output-on-failure -j"$jobs" 2>&1 | tee "$log_dir/ctest.log"
  # "97% tests passed, 1 tests failed out of 35"
  line=$(grep -E 'tests passed, [0-9]+ tests? failed out of [0-9]+' "$log_dir/ctest.log" |
         tail -n 1)
  if [ -n "$line" ]; then
    f=$(sed -E 's/.* ([0-9]+) tests? failed out of ([0-9]+).*/\1/' <<<"$line")
    n=$(sed -E 's/.* failed out of ([0-9]+).*/\1/' <<<"$line")
    passed=$((passed + n - f))
    failed=$((failed + f))
    [ "$f" -eq 0 ] || problems+=("ctest in $build/: $f failed")
  else
    fail_stage "ctest in $build/ ran no test"
  fi
else
  fail_stage "Release build"
fi
selected release && stage_time release "$start"

# 2. ASan/UBSan unit tests, from the clang tree the fuzz targets also come from
# (scripts/asan_tree.sh; built here together with the fuzz targets, so that one -j build keeps
# both cores busy and stage 3 finds them built). The binaries are single-threaded, so they run as gtest shards side by side,
# `jobs` at a time (core_tests, the longest, in two shards): the stage's wall time is about its
# CPU time over the cores instead of the sum of the binaries.
asan_targets=(core_tests api_tests executor_tests service_tests)
declare -A asan_shards=([core_tests]=2)
# Runs one shard and writes its exit code beside its log.
run_asan_shard() {  # bin log shard_index shard_count
  # A hung test must not eat CI's budget: KILL, since servers under test may trap SIGTERM.
  # 2400 s: ASan core_tests took 876 s on a loaded 2-core machine (2026-12-15, g++ -O0).
  # The property tests sample here (memory errors show on a sample; the Release run above
  # takes their full counts): 40 orders per stability case, 20 heightmap orders.
  GTEST_SHARD_INDEX=$3 GTEST_TOTAL_SHARDS=$4 \
  JP_STABILITY_ORDERS=${ASAN_STABILITY_ORDERS:-40} JP_HEIGHTMAP_ORDERS=${ASAN_HEIGHTMAP_ORDERS:-20} \
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    timeout -s KILL "${ASAN_TIMEOUT_S:-2400}" "$1" >"$2" 2>&1
  echo $? >"$2.rc"
}
start=$SECONDS
asan_build_targets=("${asan_targets[@]}")
selected fuzz && asan_build_targets+=(fuzz_targets)
if ! selected asan; then
  skipped asan
elif scripts/asan_tree.sh "$asan" "$jobs" "${asan_build_targets[@]}"; then
  echo "test.sh: stage asan build took $((SECONDS - start)) s"
  shard_logs=()
  for t in "${asan_targets[@]}"; do
    bin=$(find "$asan/tests" -maxdepth 2 -type f -name "$t" -perm -u+x | head -n 1)
    if [ -z "$bin" ]; then fail_stage "ASan $t not built"; continue; fi
    n=${asan_shards[$t]:-1}
    for ((i = 0; i < n; i++)); do
      while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n; done
      log="$log_dir/$t.$i.log"
      shard_logs+=("$log")
      run_asan_shard "$bin" "$log" "$i" "$n" &
    done
  done
  wait
  for log in "${shard_logs[@]}"; do
    name=$(basename "$log" .log)  # core_tests.0
    cat "$log"
    rc=$(cat "$log.rc" 2>/dev/null || echo 1)
    [ "$rc" -eq 137 ] && echo "test.sh: $name killed after ${ASAN_TIMEOUT_S:-2400} s"
    # gtest: "[  PASSED  ] 12 tests." / "[  FAILED  ] 2 tests, listed below:"
    p=$(grep -E '^\[  PASSED  \] [0-9]+ test' "$log" | sed -E 's/[^0-9]*([0-9]+).*/\1/' | tail -n 1)
    f=$(grep -E '^\[  FAILED  \] [0-9]+ test' "$log" | sed -E 's/[^0-9]*([0-9]+).*/\1/' | tail -n 1)
    passed=$((passed + ${p:-0}))
    failed=$((failed + ${f:-0}))
    if [ "$rc" -ne 0 ]; then
      problems+=("ASan $name exited $rc")
      [ -n "${f:-}" ] && [ "${f:-0}" -gt 0 ] || failed=$((failed + 1))  # a crash counts as one
    fi
  done
else
  fail_stage "ASan build (scripts/asan_tree.sh $asan)"
fi
selected asan && stage_time asan "$start"

# 3. Fuzzing: each libFuzzer target for FUZZ_SECONDS (default 60) s, two at a time on two cores
# (scripts/fuzz.sh, in the same tree as stage 2); each target counts like a test, a failure's
# reproducer stays in $asan/artifacts/<target>/.
start=$SECONDS
if ! selected fuzz; then
  skipped fuzz
else
  FUZZ_BUILD_DIR=$asan scripts/fuzz.sh "${FUZZ_SECONDS:-60}" 2>&1 | tee "$log_dir/fuzz.log"
  line=$(grep -E '^fuzz.sh: [0-9]+ passed, [0-9]+ failed' "$log_dir/fuzz.log" | tail -n 1)
  if [ -n "$line" ]; then
    p=$(sed -E 's/^fuzz.sh: ([0-9]+) passed.*/\1/' <<<"$line")
    f=$(sed -E 's/.* ([0-9]+) failed$/\1/' <<<"$line")
    passed=$((passed + p))
    failed=$((failed + f))
    [ "$f" -eq 0 ] || problems+=("fuzzing: $f failed (scripts/fuzz.sh; $asan/artifacts/)")
  else
    fail_stage "fuzzing (scripts/fuzz.sh) did not finish"
  fi
  stage_time fuzz "$start"
fi

# 4. The container image: built with buildah on a base made from Debian packages, then the e2e
# smoke test and the connection-exhaustion tests against its server. Counted as one test; when
# the tools cannot be installed or used here image.sh says "image stage skipped: <reason>" (exit
# 77) and nothing is counted. IMAGE_STAGE=0 skips it by hand.
# CI must end well inside 90 min on a busy 2-core machine: a cold image build takes 11-30 min,
# so it starts only while IMAGE_START_BY_S (default 3600 s) of the run has not passed.
start=$SECONDS
if ! selected image; then
  skipped image
elif [ "${IMAGE_STAGE:-1}" = 0 ]; then
  echo "image stage skipped: IMAGE_STAGE=0"
elif [ "$SECONDS" -gt "${IMAGE_START_BY_S:-3600}" ]; then
  echo "image stage skipped: the run is at ${SECONDS} s, past IMAGE_START_BY_S=${IMAGE_START_BY_S:-3600}"
else
  # TERM first: image.sh's trap removes its containers and servers. 1800 s: a cold build
  # (base, packages, compile without ccache) took 673 s on a loaded 2-core machine (2026-12-24).
  timeout -k 60 "${IMAGE_TIMEOUT_S:-1800}" scripts/image.sh
  image_rc=$?
  case $image_rc in
    0) passed=$((passed + 1)) ;;
    77) ;;
    124) fail_stage "image: scripts/image.sh timed out after ${IMAGE_TIMEOUT_S:-1800} s" ;;
    *) fail_stage "image: scripts/image.sh exited $image_rc" ;;
  esac
  stage_time image "$start"
fi

rm -rf "$log_dir"
for p in "${problems[@]}"; do echo "test.sh: FAILED: $p"; done
[ "$stages" = "$all_stages" ] || echo "test.sh: only the stages $stages ran (TEST_STAGES)"
echo "test.sh: the run took ${SECONDS} s"
echo "test.sh: $passed passed, $failed failed"
[ "$failed" -eq 0 ] && [ ${#problems[@]} -eq 0 ]
