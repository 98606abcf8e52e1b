"""Two replicas on one PostgreSQL database (`serve --store postgres`): 1000 orders spread over
both, one replica killed -9 mid-run and restarted, and every job done exactly once, none lost,
checked through the API (attempts and each job's event log) and the replicas' logs.

Needs a test database: JP_TEST_POSTGRES_URL (scripts/test.sh runs ctest under scripts/pg.sh,
which sets it); without it the test is skipped, saying so. Each run gets a schema of its own
(psql creates and drops it)."""

import json
import os
import re
import subprocess
import threading
import time
import unittest

import harness
from harness import random_order
from test_callbacks import Receiver, callback_events, verify_signature
from test_replicas import sse_events

PG_URL = os.environ.get("JP_TEST_POSTGRES_URL", "")
ORDERS = 1000


def psql(sql):
    subprocess.run(["psql", PG_URL, "-v", "ON_ERROR_STOP=1", "-q", "-c", sql], check=True,
                   capture_output=True, timeout=60)


def metric(server, name, state):
    """A gauge of GET /metrics: jampacker_jobs{state="succeeded"}, or one without labels."""
    _, _, body = server.request("GET", "/metrics")
    labels = r'\{state="%s"\}' % state if state else ""
    match = re.search(r'^%s%s (\d+)$' % (name, labels), body.decode(), re.M)
    return int(match.group(1)) if match else 0


@unittest.skipUnless(PG_URL, "JP_TEST_POSTGRES_URL is not set: no PostgreSQL to test against "
                             "(run under scripts/pg.sh run ..., as scripts/test.sh does)")
class PostgresReplicasTest(harness.ServerTestCase):

    def setUp(self):
        super().setUp()
        self.schema = "jp_e2e_%d" % os.getpid()
        psql("DROP SCHEMA IF EXISTS %s CASCADE; CREATE SCHEMA %s" % (self.schema, self.schema))
        self.url = PG_URL + ("&" if "?" in PG_URL else "?") + \
            "options=-csearch_path%3D" + self.schema

    def tearDown(self):
        super().tearDown()
        psql("DROP SCHEMA IF EXISTS %s CASCADE" % self.schema)

    def replica(self, extra=()):
        server = harness.Server(self.url, workers=2, store="postgres", extra=extra)
        self.servers.append(server)
        return server.start()

    def post_all(self, servers, orders):
        """POSTs orders[i] to servers[i % 2] (four clients at once); returns the job ids."""
        ids = [None] * len(orders)

        def client(k):
            for i in range(k, len(orders), 4):
                status, _, job = servers[i % 2].post_order(
                    orders[i], headers={"Idempotency-Key": orders[i]["order_id"]})
                assert status == 202, (status, job)
                ids[i] = job["id"]
        threads = [threading.Thread(target=client, args=(k,)) for k in range(4)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        return ids

    def test_a_replica_killed_mid_run_loses_and_repeats_nothing(self):
        a, b = self.replica(), self.replica()
        # Small orders (a few milliseconds of packing each): the run is about the store.
        orders = [random_order("PO-pg-%04d" % i, units=24, seed=i, lines=4)
                  for i in range(ORDERS)]
        ids = self.post_all([a, b], orders)
        self.assertEqual(len(set(ids)), ORDERS, "one job per order")

        # Kill a once about a third is done, while it runs jobs.
        deadline = time.monotonic() + 240
        while metric(b, "jampacker_jobs", "succeeded") < ORDERS // 3:
            self.assertLess(time.monotonic(), deadline, "a third not done in 240 s")
            time.sleep(0.05)
        # Mid-run: jobs still queued, and both of a's workers holding one.
        while metric(a, "jampacker_workers_busy", None) < 2:
            self.assertLess(time.monotonic(), deadline, "a's workers are never both busy")
            time.sleep(0.01)
        self.assertGreater(metric(b, "jampacker_jobs", "queued"), 0, "the kill is mid-run")
        a.proc.kill()
        a.proc.wait(10)
        killed_log = list(a.log)
        restarted = self.replica()  # same database; its workers get names of their own

        # Every job finishes (the killed replica's running jobs once their leases run out).
        deadline = time.monotonic() + 300
        while metric(b, "jampacker_jobs", "succeeded") < ORDERS:
            counts = {s: metric(b, "jampacker_jobs", s) for s in harness.FINISHED}
            self.assertEqual(counts["failed"] + counts["canceled"], 0, counts)
            self.assertLess(time.monotonic(), deadline,
                            "not all done within 300 s: %s" % counts)
            time.sleep(0.1)

        jobs = {j["id"]: j for j in b.list_all()}
        self.assertEqual(sorted(jobs), sorted(ids), "none lost, none extra")
        repeated = []
        for i, job_id in enumerate(ids):
            job = jobs[job_id]
            self.assertEqual(job["status"], "succeeded", harness.brief(job))
            trail = status_trail((b, restarted)[i % 2], job_id)
            # Claimed `attempts` times (each claim: queued -> running; later "running" events
            # are progress), a second claim only after the lease recovery put the job back in
            # the queue; finished once, at the end.
            claims = sum(1 for k in range(1, len(trail))
                         if trail[k - 1] == "queued" and trail[k] == "running")
            self.assertEqual(claims, job["attempts"], (job_id, trail))
            self.assertEqual(trail.count("queued"), job["attempts"], (job_id, trail))
            self.assertEqual(trail.count("succeeded"), 1, (job_id, trail))
            self.assertEqual(trail[-1], "succeeded", (job_id, trail))
            if job["attempts"] > 1:
                repeated.append(job_id)
        self.assertGreaterEqual(len(repeated), 1, "the killed replica was running jobs")
        self.assertLessEqual(len(repeated), 2, "only the killed replica's 2 running jobs ran again")

        # Each job ran to its end once: no "job finished" twice in all the replicas' logs.
        def finished(log):
            return [json.loads(line)["job"] for line in log if '"job finished"' in line]
        done = finished(killed_log) + finished(list(b.log)) + finished(list(restarted.log))
        self.assertEqual(len(done), len(set(done)), "a job finished twice")
        self.assertGreaterEqual(len(done), ORDERS - 2, "every finish logged (but a kill's own)")
        print("%d orders over 2 replicas; killed one at %d done; %d jobs ran again: %s"
              % (ORDERS, ORDERS // 3, len(repeated), repeated))

    def test_callbacks_are_delivered_once_across_replicas(self):
        """Both replicas' deliverers claim from the one store: every job's callback arrives,
        signed with the shared secret, none posted twice; the failed first attempts are
        retried (by either replica) and logged."""
        jobs, failing = 20, 10
        receiver = Receiver([500] * failing + [200])
        self.addCleanup(receiver.close)
        secret = "s" * 64
        secret_file = os.path.join(self.tmp, "callback-secret")
        with open(secret_file, "w") as f:
            f.write(secret)
        extra = ["--allow-private-callbacks", "--callback-secret-file", secret_file,
                 "--callback-retry-initial-ms", "200"]
        a, b = self.replica(extra), self.replica(extra)
        orders = [dict(harness.small_order("PO-pg-cb-%02d" % i), callback_url=receiver.url())
                  for i in range(jobs)]
        ids = self.post_all([a, b], orders)

        received = receiver.wait_for(jobs + failing, timeout=120)
        posted = [json.loads(body)["id"] for _, body, _ in received]
        # The receiver answers by arrival: the first `failing` posts got 500, the rest 200.
        self.assertEqual(sorted(posted[failing:]), sorted(ids),
                         "each job delivered once, none missed")
        for headers, body, _ in received:
            self.assertTrue(verify_signature(secret, headers["Jampacker-Signature"], body))
        for i, job_id in enumerate(ids):
            attempts = posted.count(job_id)
            events = callback_events((a, b)[i % 2], job_id, attempts)
            self.assertEqual(len(events), attempts, (job_id, events))
            self.assertTrue(events[-1]["data"]["delivered"], (job_id, events))
        # Nothing more comes: a 21st 200 would be a delivery posted twice.
        self.assertEqual(len(receiver.received), jobs + failing, posted)


PG_SH = os.path.join(harness.SOURCE_DIR, "scripts", "pg.sh")


@unittest.skipUnless(PG_URL, "JP_TEST_POSTGRES_URL is not set: PostgreSQL tests need "
                             "scripts/pg.sh (run under scripts/pg.sh run ..., as scripts/test.sh does)")
class LostDatabaseTest(harness.ServerTestCase):
    """The database goes away under a running server (a cluster of its own, so the other
    tests' database stays up): requests answer 503, and the server heals once it is back."""

    def setUp(self):
        super().setUp()
        out = subprocess.run([PG_SH, "start"], check=True, capture_output=True, text=True,
                             timeout=120).stdout
        env = dict(line.replace("export ", "", 1).split("=", 1) for line in out.splitlines())
        self.pg_dir, self.url = env["JP_PG_DIR"], env["JP_TEST_POSTGRES_URL"]

    def tearDown(self):
        super().tearDown()
        subprocess.run([PG_SH, "stop", self.pg_dir], timeout=120)

    def wait_answer(self, server, path, wanted, timeout=60):
        deadline = time.monotonic() + timeout
        while True:
            status, _, doc = server.json_request("GET", path)
            if status == wanted:
                return doc
            self.assertLess(time.monotonic(), deadline, "no %d for %s: %s %s"
                            % (wanted, path, status, doc))
            time.sleep(0.05)

    def test_requests_answer_503_while_the_database_is_down(self):
        server = harness.Server(self.url, workers=1, store="postgres")
        self.servers.append(server)
        server.start()
        _, _, job = server.post_order(harness.small_order("PO-lost-1"))
        server.wait_finished(job["id"])

        subprocess.run([PG_SH, "down", self.pg_dir], check=True, timeout=120)
        problem = self.wait_answer(server, "/v1/jobs/" + job["id"], 503)
        self.assertEqual(problem["status"], 503, problem)
        status, _, doc = server.post_order(harness.small_order("PO-lost-2"))
        self.assertEqual(status, 503, doc)
        self.assertTrue(server.alive(), "the server outlives its database")

        subprocess.run([PG_SH, "up", self.pg_dir], check=True, timeout=120)
        self.assertEqual(self.wait_answer(server, "/v1/jobs/" + job["id"], 200)["status"],
                         "succeeded")
        status, _, again = server.post_order(harness.small_order("PO-lost-3"))
        self.assertEqual(status, 202, again)
        self.assertEqual(server.wait_finished(again["id"])["status"], "succeeded",
                         "the workers claim again once the database is back")


def status_trail(server, job_id):
    """The statuses of a finished job's whole event log (the stream ends with the job)."""
    events = list(sse_events(server, job_id, last_event_id=0))
    assert [e["id"] for e in events] == list(range(1, len(events) + 1)), "no gap"
    return [e["data"]["status"] for e in events if e["event"] == "status"]


if __name__ == "__main__":
    unittest.main()
