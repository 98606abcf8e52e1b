#!/usr/bin/env python3
"""Throughput of 1 and 2 replicas on one PostgreSQL (`serve --store postgres`).

For each replica count: a fresh schema, the replicas (WORKERS packing threads each), ORDERS
orders POSTed round-robin over them by 8 client threads, then the wait until every job has
succeeded. Prints the accept rate (POSTs/s) and the end-to-end rate (jobs done per second, from
the first POST to the last success) per row.

  scripts/pg.sh run python3 bench/replicas_bench.py build/service/jampacker [ORDERS] [WORKERS]

BENCH_UNITS (default 150) sets each order's size: 150 units of 10 SKUs keeps the workers busy
(packing-bound), 24 units of 4 SKUs makes the run about HTTP and the store.

Uses tests/e2e/harness.py (the e2e suite's server runner and orders)."""

import os
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests", "e2e"))
os.environ.setdefault("JAMPACKER_BIN", sys.argv[1] if len(sys.argv) > 1 else "")
import harness  # noqa: E402

PG_URL = os.environ.get("JP_TEST_POSTGRES_URL", "")
ORDERS = int(sys.argv[2]) if len(sys.argv) > 2 else 600
WORKERS = int(sys.argv[3]) if len(sys.argv) > 3 else 2
UNITS = int(os.environ.get("BENCH_UNITS", "150"))


def psql(sql):
    subprocess.run(["psql", PG_URL, "-q", "-v", "ON_ERROR_STOP=1", "-c", sql], check=True,
                   capture_output=True)


def succeeded(server):
    _, _, body = server.request("GET", "/metrics")
    for line in body.decode().splitlines():
        if line.startswith('jampacker_jobs{state="succeeded"}'):
            return int(line.split()[-1])
    return 0


def run(replicas):
    schema = "jp_bench_%d" % replicas
    psql("DROP SCHEMA IF EXISTS %s CASCADE; CREATE SCHEMA %s" % (schema, schema))
    url = PG_URL + ("&" if "?" in PG_URL else "?") + "options=-csearch_path%3D" + schema
    servers = [harness.Server(url, workers=WORKERS, store="postgres").start()
               for _ in range(replicas)]
    orders = [harness.random_order("PO-b-%05d" % i, units=UNITS, seed=i, lines=10 if UNITS >= 100 else 4)
              for i in range(ORDERS)]
    try:
        started = time.monotonic()

        def client(k):
            for i in range(k, ORDERS, 8):
                status, _, doc = servers[i % replicas].post_order(orders[i])
                assert status == 202, (status, doc)
        threads = [threading.Thread(target=client, args=(k,)) for k in range(8)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        posted = time.monotonic() - started
        while succeeded(servers[0]) < ORDERS:
            time.sleep(0.05)
        done = time.monotonic() - started
        print("%d replica(s) x %d workers: %d orders of %d units, accepted %.0f/s, "
              "done %.1f jobs/s (%.1f s)" % (replicas, WORKERS, ORDERS, UNITS, ORDERS / posted,
                                             ORDERS / done, done), flush=True)
    finally:
        for s in servers:
            s.terminate()
        psql("DROP SCHEMA IF EXISTS %s CASCADE" % schema)


if __name__ == "__main__":
    if not PG_URL or not os.access(harness.BINARY, os.X_OK):
        sys.exit(__doc__)
    for n in (1, 2):
        run(n)
