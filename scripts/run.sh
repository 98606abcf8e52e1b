#!/usr/bin/env bash
# Builds the release `jampacker` and serves on 127.0.0.1:8080 with ./jampacker.db.
# Extra arguments go to `jampacker serve` after the defaults (e.g. `--workers 4`).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
scripts/deps.sh build
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build --target jampacker -j"$(nproc)"
exec build/service/jampacker serve --host 127.0.0.1 --port 8080 --db ./jampacker.db "$@"
