"""kill -9 with jobs queued and running, restart on the same database: nothing accepted is lost
or duplicated, and every job ends succeeded; clients that retry with an Idempotency-Key through
the kill create no duplicate."""

import http.client
import json
import threading
import time
import unittest

import harness
from harness import big_order, small_order


class CrashTest(harness.ServerTestCase):

    def test_kill_9_and_restart_loses_and_duplicates_nothing(self):
        args = dict(workers=1, extra=["--job-time-budget-ms", "120000"])
        server = self.start_server(**args)
        accepted, orders = [], {}
        for i in range(30):
            # The first keeps the worker busy (seconds); four more medium ones (~1 s) wait behind it.
            if i == 0:
                order = big_order("PO-crash-0")
            elif i % 6 == 0:
                order = big_order("PO-crash-%d" % i, units=20000, seconds=1)
            else:
                order = small_order("PO-crash-%d" % i)
            status, _, job = server.post_order(order)
            self.assertEqual(status, 202, job)
            accepted.append(job["id"])
            orders[job["id"]] = order
        self.assertEqual(len(set(accepted)), 30)
        server.wait_status(accepted[0], "running")
        time.sleep(0.2)  # let the worker get well into the big order
        states = {j["id"]: j["status"] for j in server.list_all()}
        self.assertIn("queued", states.values(), "the kill must find work still queued")
        server.proc.kill()
        server.proc.wait(10)

        restarted = self.start_server(**args)  # same db file
        deadline = time.monotonic() + 120
        for job_id in accepted:
            job = restarted.wait_finished(job_id, timeout=max(1, deadline - time.monotonic()))
            self.assertEqual(job["status"], "succeeded", harness.brief(job))
            self.check_plan(orders[job_id], job["result"])
        jobs = restarted.list_all()
        ids = [j["id"] for j in jobs]
        self.assertEqual(len(ids), 30, "no job lost or added")
        self.assertEqual(sorted(ids), sorted(accepted), "exactly the accepted jobs")
        crashed = [j for j in jobs if j["id"] == accepted[0]][0]
        self.assertGreaterEqual(crashed["attempts"], 2, "the running job was claimed again after the crash")

    def test_idempotent_retries_through_kill_9_create_no_duplicate(self):
        """Clients POST with an Idempotency-Key while the server is killed; some POSTs go
        unanswered (committed or not, the client cannot know). Retrying every key after the
        restart gives each key exactly one job: the same id where an answer had arrived."""
        args = dict(workers=1)
        server = self.start_server(**args)
        keys = ["PO-retry-%02d-attempt" % i for i in range(40)]
        bodies = {k: json.dumps(small_order(k[:-len("-attempt")])).encode() for k in keys}
        answered, unanswered, refused = {}, [], []  # key -> job id; keys without an answer
        lock = threading.Lock()

        def post(key):
            try:
                status, _, data = server.request("POST", "/v1/orders", bodies[key],
                                                 {"Idempotency-Key": key}, timeout=10)
            except (OSError, http.client.HTTPException):
                with lock:
                    unanswered.append(key)
                return
            with lock:
                if status in (200, 202):
                    answered[key] = json.loads(data)["id"]
                else:
                    refused.append((key, status, data))

        def client(part):
            for key in part:
                post(key)

        threads = [threading.Thread(target=client, args=(keys[i::4],)) for i in range(4)]
        for t in threads:
            t.start()
        deadline = time.monotonic() + 60
        while True:  # kill once some POSTs were answered, while others are still being sent
            with lock:
                if len(answered) >= 8:
                    break
            self.assertLess(time.monotonic(), deadline, "no POST answered within 60 s")
            time.sleep(0.005)
        server.proc.kill()
        server.proc.wait(10)
        for t in threads:
            t.join(60)
        self.assertEqual(refused, [])
        self.assertEqual(len(answered) + len(unanswered), len(keys))
        self.assertGreater(len(unanswered), 0, "the kill must leave some POSTs unanswered")

        restarted = self.start_server(**args)  # same db file
        job_of, replayed_unanswered = {}, 0
        for key in keys:  # every client retries, answered or not: that is what a client does
            status, headers, job = restarted.json_request("POST", "/v1/orders", bodies[key],
                                                          {"Idempotency-Key": key})
            self.assertIn(status, (200, 202), job)
            job_of[key] = job["id"]
            if key in answered:
                self.assertEqual(job["id"], answered[key], "same key, same job after the restart")
                self.assertEqual(headers.get("idempotency-replayed"), "true")
            elif headers.get("idempotency-replayed") == "true":
                replayed_unanswered += 1  # committed before the kill, answer lost
            # A second retry of the same key changes nothing.
            status, headers, again = restarted.json_request("POST", "/v1/orders", bodies[key],
                                                            {"Idempotency-Key": key})
            self.assertEqual((status in (200, 202), again["id"]), (True, job["id"]))
            self.assertEqual(headers.get("idempotency-replayed"), "true")
        self.assertEqual(len(set(job_of.values())), len(keys), "one job per key")
        jobs = restarted.list_all()
        self.assertEqual(len(jobs), len(keys), "job count equals distinct keys: no duplicate")
        self.assertEqual(sorted(j["id"] for j in jobs), sorted(job_of.values()))
        for key in keys:
            job = restarted.wait_finished(job_of[key], timeout=60)
            self.assertEqual(job["status"], "succeeded", harness.brief(job))
        print("idempotent retries: %d answered, %d unanswered (%d of those had been committed)"
              % (len(answered), len(unanswered), replayed_unanswered))


if __name__ == "__main__":
    unittest.main()
