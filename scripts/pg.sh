#!/usr/bin/env bash
# A throwaway PostgreSQL (Debian's postgresql package, 15 on Debian 12) for the tests: a fresh
# cluster in a temp dir, reached through a Unix socket in that dir only (no TCP port, so several
# can run side by side), trust authentication, user and database "jampacker".
#   scripts/pg.sh run CMD [ARGS...]  starts it, runs CMD with JP_TEST_POSTGRES_URL set to its
#                                    URL, stops it and removes the dir; exits with CMD's status
#   eval "$(scripts/pg.sh start)"    starts it; sets JP_TEST_POSTGRES_URL and JP_PG_DIR
#   scripts/pg.sh stop [DIR]         stops the one in DIR (default $JP_PG_DIR), removes DIR
#   scripts/pg.sh down|up DIR        stops (immediately, as a crash would) or restarts the server
#                                    in DIR, keeping its data (the e2e test of a lost database)
# PostgreSQL refuses to run as root: as root (CI) the cluster belongs to the system user
# `postgres` (created by the package), run through runuser. JP_PG_FSYNC=on keeps fsync on (for
# benchmarks; tests do not need their data to survive a power loss).
set -euo pipefail

bindir=${JP_PG_BINDIR:-$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -n 1)}
if [ -z "$bindir" ] || [ ! -x "$bindir/initdb" ]; then
  echo "pg.sh: no PostgreSQL server binaries under /usr/lib/postgresql (scripts/deps.sh test)" >&2
  exit 1
fi

as_owner() {
  if [ "$(id -u)" -eq 0 ]; then runuser -u postgres -- "$@"; else "$@"; fi
}

start() {
  local dir
  dir=$(mktemp -d /tmp/jampacker-pg.XXXXXX)
  chmod 700 "$dir"
  [ "$(id -u)" -eq 0 ] && chown postgres: "$dir"
  as_owner "$bindir/initdb" -D "$dir/data" -U jampacker --auth=trust -E UTF8 --locale=C -N \
    >"$dir/initdb.log" 2>&1 || { cat "$dir/initdb.log" >&2; rm -rf "$dir"; return 1; }
  # In the cluster's own configuration, so `up` restarts it the same way.
  printf "listen_addresses = ''\nunix_socket_directories = '%s'\nfsync = %s\nmax_connections = 300\n" \
    "$dir" "${JP_PG_FSYNC:-off}" | as_owner tee -a "$dir/data/postgresql.conf" >/dev/null
  if ! up "$dir"; then
    cat "$dir/server.log" >&2
    rm -rf "$dir"
    return 1
  fi
  as_owner "$bindir/createdb" -h "$dir" -U jampacker jampacker
  echo "JP_PG_DIR=$dir"
  echo "JP_TEST_POSTGRES_URL=postgresql://jampacker@/jampacker?host=$dir"
}

# -w: returns once the server accepts connections (or fails within -t seconds).
up() {
  as_owner "$bindir/pg_ctl" -D "$1/data" -l "$1/server.log" -w -t 60 start >/dev/null
}

down() {
  as_owner "$bindir/pg_ctl" -D "$1/data" -m immediate -w stop >/dev/null
}

stop() {
  local dir=$1
  [ -d "$dir/data" ] || { echo "pg.sh: no cluster in '$dir'" >&2; return 1; }
  as_owner "$bindir/pg_ctl" -D "$dir/data" -m fast -w stop >/dev/null || true
  rm -rf "$dir"
}

case "${1:-}" in
  start)
    start | sed 's/^/export /'
    ;;
  stop)
    stop "${2:-${JP_PG_DIR:-}}"
    ;;
  up | down)
    [ -d "${2:-}/data" ] || { echo "usage: $0 $1 DIR" >&2; exit 2; }
    "$1" "$2"
    ;;
  run)
    shift
    [ $# -gt 0 ] || { echo "usage: $0 run CMD [ARGS...]" >&2; exit 2; }
    vars=$(start) || exit 1
    JP_PG_DIR=$(sed -n 's/^JP_PG_DIR=//p' <<<"$vars")
    JP_TEST_POSTGRES_URL=$(sed -n 's/^JP_TEST_POSTGRES_URL=//p' <<<"$vars")
    export JP_TEST_POSTGRES_URL
    trap 'stop "$JP_PG_DIR"' EXIT
    echo "pg.sh: PostgreSQL at $JP_TEST_POSTGRES_URL" >&2
    set +e
    "$@"
    rc=$?
    exit $rc
    ;;
  *)
    echo "usage: $0 run CMD [ARGS...] | start | stop [DIR] | down DIR | up DIR" >&2
    exit 2
    ;;
esac
