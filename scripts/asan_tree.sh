#!/usr/bin/env bash
# Configures and builds the one sanitizer tree that both the ASan unit tests (scripts/test.sh
# stage 2) and the fuzz targets (scripts/fuzz.sh) come from, so its libraries compile once: clang,
# every library with ASan + UBSan and libFuzzer's coverage instrumentation
# (-DJAMPACKER_FUZZ=ON: -fsanitize=address,undefined,fuzzer-no-link), the fuzz targets linked
# with -fsanitize=fuzzer, the gtest binaries as ordinary ASan programs. -O1 without NDEBUG:
# assertions stay on; line tables for the sanitizers' stack traces.
#   scripts/asan_tree.sh DIR JOBS CMAKE_TARGET...      (e.g. build-asan 2 core_tests fuzz_targets)
# Exit 2 when clang++ is missing (scripts/deps.sh test installs clang and libfuzzer-14-dev),
# 1 when the configure or the build fails.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
build=$1
jobs=$2
shift 2

if ! command -v clang++ >/dev/null 2>&1; then
  echo "asan_tree.sh: clang++ not found (scripts/deps.sh test installs clang and libfuzzer-14-dev)"
  exit 2
fi
# JAMPACKER_SANITIZE=OFF: a tree configured by hand with it (g++'s flags) must not add them twice.
cmake -S . -B "$build" -DJAMPACKER_FUZZ=ON -DJAMPACKER_SANITIZE=OFF -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -gline-tables-only" &&
  cmake --build "$build" -j"$jobs" --target "$@" || exit 1
