#!/usr/bin/env bash
# HTTP benchmark: jampacker (SQLite store, temp db) against nginx serving a static file of the
# same size as a GET /v1/jobs/{id} answer, with identical wrk settings; then POST of small orders
# (each one durable before its 202) and GET latency while every worker packs a big order; then
# GET and nginx again while the workers pack and BURNERS CPU-burning processes run beside them
# (the "busy machine" of docs/benchmarks.md). Prints a table and whether the targets are met.
# Loopback only; every run is bounded by wrk -d.
#
#   bench/http_bench.sh                     (env: BUILD_DIR=build WRK_THREADS=2 WRK_CONNECTIONS=64
#                                            WRK_DURATION=10s WORKERS=<cores> BUSY_CONNECTIONS=8
#                                            BIG_UNITS=200000 BIG_JOBS=3*WORKERS BURNERS=2
#                                            SERVE_FLAGS=<extra serve flags> WRK_NICE=0)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

BUILD_DIR=${BUILD_DIR:-build}
THREADS=${WRK_THREADS:-2}
CONNECTIONS=${WRK_CONNECTIONS:-64}
DURATION=${WRK_DURATION:-10s}
WORKERS=${WORKERS:-$(nproc)}
BUSY_CONNECTIONS=${BUSY_CONNECTIONS:-8}
BIG_UNITS=${BIG_UNITS:-200000}
BIG_JOBS=${BIG_JOBS:-$((6 * WORKERS))}  # enough ~7 s jobs to keep every worker busy through the packing runs
BURNERS=${BURNERS:-2}
WRK_NICE=${WRK_NICE:-0}  # e.g. -10 (root): wrk's own scheduling delays then count less in p99
SERVE_FLAGS=${SERVE_FLAGS:-}

for tool in wrk nginx curl cmake; do
  command -v "$tool" >/dev/null || { echo "http_bench: $tool is missing (scripts/deps.sh test)"; exit 1; }
done

cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD_DIR" --target jampacker -j"$(nproc)" >/dev/null
bin="$BUILD_DIR/service/jampacker"

work=$(mktemp -d /tmp/jampacker-http-bench.XXXXXX)
chmod 755 "$work"  # nginx workers run as another user and must read www/
server_pid=""
nginx_pid=""
burner_pids=()
cleanup() {
  for pid in "${burner_pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  [ -n "$server_pid" ] && kill "$server_pid" 2>/dev/null && wait "$server_pid" 2>/dev/null || true
  [ -n "$nginx_pid" ] && kill "$nginx_pid" 2>/dev/null && wait "$nginx_pid" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

free_port() {
  /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'
}

# --- the server ----------------------------------------------------------------------------
"$bin" serve --host 127.0.0.1 --port 0 --db "$work/bench.db" --store sqlite --workers "$WORKERS" \
  --max-queue 10000000 --job-time-budget-ms 600000 --grace-ms 1000 $SERVE_FLAGS 2>"$work/server.log" &
server_pid=$!
port=""
for _ in $(seq 1 200); do
  port=$(grep -m1 '"msg":"listening"' "$work/server.log" 2>/dev/null | sed -E 's/.*"port":([0-9]+).*/\1/' || true)
  [ -n "$port" ] && break
  sleep 0.05
done
[ -n "$port" ] || { echo "http_bench: server did not start"; cat "$work/server.log"; exit 1; }
base="http://127.0.0.1:$port"

small_order='{"order_id":"PO-bench","bin":{"size":[1200,800,1000]},"items":[{"sku":"A","size":[400,300,200],"quantity":3,"weight":4.5},{"sku":"B","size":[250,250,250],"quantity":2}]}'
job_id=$(curl -fsS -H 'Content-Type: application/json' -H 'Prefer: wait=30' -d "$small_order" "$base/v1/orders" |
  sed -E 's/.*"id":"(j[0-9a-f]+)".*/\1/')
curl -fsS -o "$work/job.json" "$base/v1/jobs/$job_id"
grep -q '"status":"succeeded"' "$work/job.json" || { echo "http_bench: the first job did not succeed"; exit 1; }
body_bytes=$(stat -c %s "$work/job.json")

# --- nginx with a file of the same size ----------------------------------------------------
nginx_port=$(free_port)
mkdir -p "$work/www"
cp "$work/job.json" "$work/www/job.json"
chmod 644 "$work/www/job.json"
sed -e "s|@PREFIX@|$work|g" -e "s|@PORT@|$nginx_port|g" -e "s|@WORKERS@|$(nproc)|g" \
  bench/nginx/nginx.conf.template >"$work/nginx.conf"
nginx -p "$work" -c "$work/nginx.conf" &
nginx_pid=$!
for _ in $(seq 1 100); do curl -fsS -o /dev/null "http://127.0.0.1:$nginx_port/job.json" 2>/dev/null && break; sleep 0.05; done

# --- wrk runs --------------------------------------------------------------------------------
# "Latency Distribution" lines ("50%  1.23ms") to milliseconds.
to_ms() {
  awk -v v="$1" 'BEGIN { n = v + 0; if (v ~ /us$/) n /= 1000; else if (v ~ /ms$/) n += 0;
                         else if (v ~ /s$/) n *= 1000; printf "%.2f", n }'
}
rows=()
declare -A rps p50 p99 non2xx
run_wrk() {  # name connections url [lua script]
  local name=$1 conns=$2 url=$3 script=${4:-}
  local out="$work/wrk-$name.txt"
  nice -n "$WRK_NICE" wrk -t"$THREADS" -c"$conns" -d"$DURATION" --latency ${script:+-s "$script"} "$url" >"$out"
  rps[$name]=$(awk '/^Requests\/sec:/ { printf "%.0f", $2 }' "$out")
  p50[$name]=$(to_ms "$(awk '$1 == "50%" { print $2 }' "$out")")
  p99[$name]=$(to_ms "$(awk '$1 == "99%" { print $2 }' "$out")")
  non2xx[$name]=$(awk '/Non-2xx or 3xx responses:/ { print $5 }' "$out")
  non2xx[$name]=${non2xx[$name]:-0}
  local total
  total=$(awk '/requests in/ { print $1 }' "$out")
  echo "$name: $total requests, ${non2xx[$name]} non-2xx, ${rps[$name]} req/s, p50 ${p50[$name]} ms, p99 ${p99[$name]} ms" >&2
  rows+=("$name")
}

cat >"$work/post.lua" <<LUA
wrk.method = "POST"
wrk.headers["Content-Type"] = "application/json"
wrk.body = [[$small_order]]
LUA

run_wrk nginx "$CONNECTIONS" "http://127.0.0.1:$nginx_port/job.json"
run_wrk get "$CONNECTIONS" "$base/v1/jobs/$job_id"
run_wrk nginx_low "$BUSY_CONNECTIONS" "http://127.0.0.1:$nginx_port/job.json"  # the machine's noise floor
run_wrk get_idle_low "$BUSY_CONNECTIONS" "$base/v1/jobs/$job_id"
run_wrk post "$CONNECTIONS" "$base/v1/orders" "$work/post.lua"
post_seconds=$(awk '/requests in/ { sub(/s,?$/, "", $4); print $4 }' "$work/wrk-post.txt")
post_total=$(awk '/requests in/ { print $1 }' "$work/wrk-post.txt")
accepted_per_s=$(awk -v n="$post_total" -v bad="${non2xx[post]}" -v s="$post_seconds" 'BEGIN { printf "%.0f", (n - bad) / s }')

# Let the workers drain the small orders, then give every worker a big order to pack.
for _ in $(seq 1 600); do
  grep -q '^jampacker_queue_depth 0$' <(curl -fsS "$base/metrics") && break
  sleep 0.5
done
/usr/bin/python3 - "$BIG_UNITS" "$WORKERS" >"$work/big.json" <<'PY'
import json, random, sys
units, workers = int(sys.argv[1]), int(sys.argv[2])
rng = random.Random(7)
items = [{"sku": "S%02d" % i, "size": [rng.randint(8, 40) * 10, rng.randint(8, 40) * 10, rng.randint(5, 30) * 10],
          "quantity": units // 50, "weight": 1} for i in range(50)]
print(json.dumps({"order_id": "PO-big", "bin": {"size": [1200, 1000, 1800]}, "items": items}))
PY
big_ids=()
for _ in $(seq 1 "$BIG_JOBS"); do
  big_ids+=("$(curl -fsS -H 'Content-Type: application/json' --data-binary @"$work/big.json" "$base/v1/orders" |
    sed -E 's/.*"id":"(j[0-9a-f]+)".*/\1/')")
done
busy=0
for _ in $(seq 1 200); do
  busy=$(curl -fsS "$base/metrics" | awk '/^jampacker_workers_busy / { print $2 + 0 }')
  [ "$busy" = "$WORKERS" ] && break
  sleep 0.05
done
run_wrk get_busy "$BUSY_CONNECTIONS" "$base/v1/jobs/$job_id"
busy_after=$(curl -fsS "$base/metrics" | awk '/^jampacker_workers_busy / { print $2 + 0 }')
# The busy machine: CPU burners beside the packing workers, at normal priority.
for _ in $(seq 1 "$BURNERS"); do
  /bin/sh -c 'while :; do :; done' &
  burner_pids+=($!)
done
run_wrk nginx_burn "$CONNECTIONS" "http://127.0.0.1:$nginx_port/job.json"
run_wrk get_burn "$CONNECTIONS" "$base/v1/jobs/$job_id"
run_wrk get_burn_low "$BUSY_CONNECTIONS" "$base/v1/jobs/$job_id"
busy_burn_after=$(curl -fsS "$base/metrics" | awk '/^jampacker_workers_busy / { print $2 + 0 }')
for pid in "${burner_pids[@]}"; do kill "$pid" 2>/dev/null || true; done
burner_pids=()
for id in "${big_ids[@]}"; do curl -fsS -o /dev/null -X POST "$base/v1/jobs/$id/cancel" || true; done

# --- report ----------------------------------------------------------------------------------
verdict() { if awk "BEGIN { exit !($1) }"; then echo met; else echo "NOT met"; fi; }
ratio=$(awk -v a="${rps[get]}" -v b="${rps[nginx]}" 'BEGIN { printf "%.2f", a / b }')
ratio_burn=$(awk -v a="${rps[get_burn]}" -v b="${rps[nginx_burn]}" 'BEGIN { printf "%.2f", a / b }')
echo
echo "wrk -t$THREADS -d$DURATION --latency; $(nproc) cores; jampacker --workers $WORKERS --store sqlite $SERVE_FLAGS; body $body_bytes bytes; $BURNERS burners; wrk nice $WRK_NICE; load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "| run | connections | req/s | p50 ms | p99 ms | non-2xx |"
echo "|---|---:|---:|---:|---:|---:|"
label() {
  case $1 in
    nginx) echo "nginx, static file of $body_bytes bytes" ;;
    get) echo "GET /v1/jobs/{id} (idle workers)" ;;
    nginx_low) echo "nginx, same file, low concurrency" ;;
    get_idle_low) echo "GET /v1/jobs/{id} (idle workers, low concurrency)" ;;
    post) echo "POST /v1/orders (small order, durable 202)" ;;
    get_busy) echo "GET /v1/jobs/{id} while $busy_after/$WORKERS workers pack $BIG_UNITS-unit orders" ;;
    nginx_burn) echo "nginx, same file, while the workers pack and $BURNERS burners run" ;;
    get_burn) echo "GET /v1/jobs/{id} while $busy_burn_after/$WORKERS workers pack and $BURNERS burners run" ;;
    get_burn_low) echo "the same, low concurrency" ;;
  esac
}
for r in "${rows[@]}"; do
  conns=$CONNECTIONS
  case $r in nginx_low|get_idle_low|get_busy|get_burn_low) conns=$BUSY_CONNECTIONS ;; esac
  echo "| $(label "$r") | $conns | ${rps[$r]} | ${p50[$r]} | ${p99[$r]} | ${non2xx[$r]} |"
done
echo
echo "GET / nginx throughput: $ratio (target >= 0.50: $(verdict "$ratio >= 0.5"))"
echo "GET p99 while all workers pack: ${p99[get_busy]} ms (target < 5 ms: $(verdict "${p99[get_busy]} < 5 && $busy_after == $WORKERS"))"
echo "durable small orders accepted: $accepted_per_s /s (target >= 1000/s: $(verdict "$accepted_per_s >= 1000"))"
echo "busy machine, GET / nginx: $ratio_burn (target >= 0.8: $(verdict "$ratio_burn >= 0.8 && $busy_burn_after == $WORKERS"))"
echo "busy machine, GET p99: ${p99[get_burn_low]} ms (target < 5 ms: $(verdict "${p99[get_burn_low]} < 5 && $busy_burn_after == $WORKERS"))"
