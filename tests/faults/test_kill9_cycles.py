"""100 kill -9 cycles under load on one SQLite database: two clients POST orders without pause,
each with its own Idempotency-Key, retrying the same key (and body) after a connection error or a
503 until an answer arrives; meanwhile the server is killed with SIGKILL and restarted on the
same file 100 times, each time after a random number (1 to 4) of new answers. Then, through the
API only: every accepted job exists exactly once, with its own order, and ends succeeded; the
store holds no other job (a retried key made no second one); every key, posted once more, gives
back its job. No fixed sleeps: every wait is for a condition, with a deadline.

A job whose worker is killed on each of its 3 attempts fails by design ("abandoned after 3
attempts": a poison order must not crash replicas forever). The killer therefore never strikes
while a job is on its last attempt (running with attempts 3, or queued with 2 for its third
claim; seen through GET /v1/jobs): it waits for that job to finish first. Every other job may
be cut down twice and must still succeed."""

import http.client
import json
import os
import random
import threading
import time
import unittest

import harness
from harness import small_order

CYCLES = int(os.environ.get("FAULT_KILL_CYCLES", "100"))
TEST_DEADLINE_S = 480  # the whole test, on a busy 2-core machine


class ServerHolder:
    """The server the clients talk to now; clients wait on it for the next one after an error."""

    def __init__(self):
        self._cv = threading.Condition()
        self._server = None
        self.generation = 0

    def set(self, server):
        with self._cv:
            self._server = server
            self.generation += 1
            self._cv.notify_all()

    def current(self):
        with self._cv:
            return self._server, self.generation

    def wait_change(self, generation, timeout):
        with self._cv:
            self._cv.wait_for(lambda: self.generation != generation, timeout)


class Client(threading.Thread):
    """Posts small orders one after another; every key is retried until it has an answer."""

    def __init__(self, holder, prefix, counter):
        super().__init__(daemon=True)
        self.holder, self.prefix, self.counter = holder, prefix, counter
        self.stop = threading.Event()
        self.accepted = {}  # key -> job id of its 200/202 answer
        self.unexpected = []  # answers other than 200/202/503
        self.retries = 0

    def run(self):
        n = 0
        while not self.stop.is_set():
            key = "%s-%05d" % (self.prefix, n)
            body = json.dumps(small_order(key)).encode()
            job_id = self.post_until_answered(key, body)
            if job_id is None:
                return
            self.accepted[key] = job_id
            self.counter.add()
            n += 1

    def post_until_answered(self, key, body):
        deadline = time.monotonic() + 120  # one key never waits longer than a few restarts
        while time.monotonic() < deadline:
            server, generation = self.holder.current()
            try:
                status, headers, data = server.request(
                    "POST", "/v1/orders", body, {"Idempotency-Key": key}, timeout=10)
            except (OSError, http.client.HTTPException):
                # Killed mid-request (committed or not, the client cannot know): the same key
                # again, on the restarted server.
                self.retries += 1
                self.holder.wait_change(generation, timeout=5)
                continue
            if status in (200, 202):
                return json.loads(data)["id"]
            if status == 503:  # retryable (Retry-After): the store was busy
                self.retries += 1
                self.holder.wait_change(generation, timeout=float(headers.get("retry-after", 1)))
                continue
            self.unexpected.append((key, status, data[:300]))
            return None
        self.unexpected.append((key, "no answer within 120 s", b""))
        return None


class Counter:
    """Answers received so far, awaited by the killer."""

    def __init__(self):
        self._cv = threading.Condition()
        self.value = 0

    def add(self):
        with self._cv:
            self.value += 1
            self._cv.notify_all()

    def wait_at_least(self, n, timeout):
        with self._cv:
            return self._cv.wait_for(lambda: self.value >= n, timeout)


class KillNineCyclesTest(harness.ServerTestCase):

    def wait_no_last_attempt(self, server, deadline, interval=0.02):
        """Waits until no job is on (or queued for) its last attempt."""
        while True:
            last = [j for j in server.list_all(status="queued") if j["attempts"] >= 2]
            last += [j for j in server.list_all(status="running") if j["attempts"] >= 3]
            if not last:
                return
            self.assertLess(time.monotonic(), deadline, "jobs stuck on their last attempt: %s" % last)
            time.sleep(interval)

    def restart(self, db_path, deadline):
        server = harness.Server(db_path, workers=2)
        self.servers.append(server)
        return server.start(timeout=max(1, min(60, deadline - time.monotonic())))

    def test_100_kill_9_cycles_under_load_lose_and_duplicate_nothing(self):
        start = time.monotonic()
        deadline = start + TEST_DEADLINE_S
        rng = random.Random(20261224)
        holder, counter = ServerHolder(), Counter()
        holder.set(self.start_server(workers=2))
        clients = [Client(holder, "K%d" % i, counter) for i in range(2)]
        for c in clients:
            c.start()

        for cycle in range(CYCLES):
            server, _ = holder.current()
            wanted = counter.value + rng.randint(1, 4)
            self.assertTrue(counter.wait_at_least(wanted, max(1, deadline - time.monotonic())),
                            "cycle %d: no new answers; log:\n%s" % (cycle, server.log_tail()))
            self.assertTrue(server.alive(), "cycle %d: the server died by itself:\n%s"
                            % (cycle, server.log_tail()))
            self.wait_no_last_attempt(server, deadline)
            server.proc.kill()
            server.proc.wait(10)
            holder.set(self.restart(server.db_path, deadline))
        # Load on the last server too, then the clients finish their keys and stop.
        self.assertTrue(counter.wait_at_least(counter.value + 4, max(1, deadline - time.monotonic())))
        for c in clients:
            c.stop.set()
        for c in clients:
            c.join(max(1, deadline - time.monotonic()))
            self.assertFalse(c.is_alive(), "a client never got its last answer")
            self.assertEqual(c.unexpected, [], "answers other than 200/202/503")
        server, _ = holder.current()

        accepted = {}
        for c in clients:
            accepted.update(c.accepted)
        by_id = {}
        for key, job_id in accepted.items():
            self.assertNotIn(job_id, by_id, "two keys answered with one job")
            by_id[job_id] = key
        for job_id in accepted.values():
            job = server.wait_finished(job_id, timeout=max(1, deadline - time.monotonic()))
            self.assertEqual(job["status"], "succeeded", harness.brief(job))
            self.assertEqual(job["order_id"], by_id[job_id], "the job holds its own order")

        jobs = server.list_all()
        ids = [j["id"] for j in jobs]
        self.assertEqual(len(ids), len(set(ids)), "a job listed twice")
        self.assertEqual(set(ids), set(accepted.values()),
                         "the store holds exactly the accepted jobs (none lost, none duplicated)")
        for key, job_id in accepted.items():
            status, headers, doc = server.post_order(small_order(key), {"Idempotency-Key": key})
            self.assertEqual((status, doc["id"]), (200, job_id), key)
            self.assertEqual(headers.get("idempotency-replayed"), "true")
        retries = sum(c.retries for c in clients)
        rerun = sum(1 for j in jobs if j["attempts"] > 1)
        print("kill -9 cycles: %d kills, %d accepted jobs (%d cut down while running and run "
              "again), %d client retries, %.1f s"
              % (CYCLES, len(accepted), rerun, retries, time.monotonic() - start))
        self.assertGreater(retries, 0, "no request was cut by a kill: the kills missed the load")


if __name__ == "__main__":
    unittest.main()
