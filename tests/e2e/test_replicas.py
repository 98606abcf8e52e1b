"""Several replicas in mind: the event log survives a restart (resumable by seq, no gap, no
duplicate), and recovery is by lease only, so two servers on one SQLite file never disturb each
other's running jobs, while a killed one's jobs are run again by the survivor within 30 s."""

import http.client
import json
import time
import unittest

import harness
from harness import big_order

BUDGET = ["--job-time-budget-ms", "180000"]


def sse_events(server, job_id, last_event_id=None, timeout=60):
    """Yields {id, event, data} from GET /v1/jobs/{id}/events as they arrive; closing the
    generator closes the connection."""
    conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=timeout)
    headers = {} if last_event_id is None else {"Last-Event-ID": str(last_event_id)}
    try:
        conn.request("GET", "/v1/jobs/%s/events" % job_id, headers=headers)
        resp = conn.getresponse()
        assert resp.status == 200, (resp.status, resp.read())
        current = {}
        for raw in resp:
            line = raw.decode("utf-8").rstrip("\r\n")
            if line == "":
                if "data" in current:
                    current["data"] = json.loads(current["data"])
                    current["id"] = int(current["id"])
                    yield current
                current = {}
            elif not line.startswith(":"):
                field, _, value = line.partition(":")
                current[field] = value[1:] if value.startswith(" ") else value
    finally:
        conn.close()


def trail(server, job_id):
    """The statuses of the job's whole event log, read from seq 0 on."""
    return [e["data"]["status"] for e in sse_events(server, job_id, last_event_id=0)
            if e["event"] == "status"]


class ReplicasTest(harness.ServerTestCase):

    def test_events_resume_by_seq_across_a_restart(self):
        server = self.start_server(workers=1, extra=BUDGET + ["--grace-ms", "0"])
        _, _, job = server.post_order(big_order("PO-events-restart", units=60000))
        seen = []
        stream = sse_events(server, job["id"], last_event_id=0)
        for event in stream:
            seen.append(event)
            if event["data"].get("status") == "running" and len(seen) >= 3:
                break
        stream.close()
        self.assertEqual([e["id"] for e in seen], list(range(1, len(seen) + 1)), "from seq 1 on")
        self.assertEqual(server.terminate(), 0)  # the running job goes back to the queue

        restarted = self.start_server(workers=1, extra=BUDGET)  # same db file
        resumed = list(sse_events(restarted, job["id"], last_event_id=seen[-1]["id"], timeout=120))
        self.assertGreater(len(resumed), 0)
        ids = [e["id"] for e in resumed]
        self.assertEqual(ids, list(range(seen[-1]["id"] + 1, seen[-1]["id"] + 1 + len(ids))),
                         "resumed right after the last seen seq: no gap, no duplicate")
        for e in resumed:
            self.assertIn(e["event"], ("status", "best"))  # "best": a better plan's summary
            if e["event"] == "status":
                harness.validate("JobSummary", e["data"])
        self.assertEqual(resumed[-1]["data"]["status"], "succeeded")
        statuses = [e["data"]["status"] for e in resumed if e["event"] == "status"]
        self.assertIn("queued", statuses, "the shutdown's requeue is in the log")
        # The whole log read afresh is exactly what the two readings saw, in order.
        whole = list(sse_events(restarted, job["id"], last_event_id=0))
        self.assertEqual([e["id"] for e in whole], list(range(1, len(whole) + 1)))
        self.assertEqual([(e["id"], e["data"]) for e in whole],
                         [(e["id"], e["data"]) for e in seen + resumed])
        # A fresh reader (no Last-Event-ID) gets the current state only, then the end.
        fresh = list(sse_events(restarted, job["id"]))
        self.assertEqual([e["id"] for e in fresh], [whole[-1]["id"]])

    def test_lease_only_recovery_with_two_servers_on_one_database(self):
        first = self.start_server(workers=1, extra=BUDGET)
        _, _, long_job = first.post_order(big_order("PO-replica-long", units=150000, seconds=20))
        first.wait_status(long_job["id"], "running", timeout=60)

        # A second replica starts, crashes and restarts on the same file while the first one
        # runs its job: neither start-up touches that job (its lease is live).
        second = self.start_server(workers=2, extra=BUDGET)
        second.kill()
        second = self.start_server(workers=2, extra=BUDGET)
        _, _, job = first.get_job(long_job["id"])
        self.assertEqual((job["status"], job["attempts"]), ("running", 1), harness.brief(job))

        # The second replica takes a job of its own (the first one's only worker is busy), then
        # the first replica is killed.
        _, _, other_job = second.post_order(big_order("PO-replica-other", units=60000))
        second.wait_status(other_job["id"], "running", timeout=60)
        _, _, job = second.get_job(long_job["id"])
        self.assertEqual(job["status"], "running", "the long job must still run at the kill")
        first.proc.kill()
        first.proc.wait(10)
        killed_at = time.monotonic()

        # The killed replica's job runs again on the survivor within 30 s (lease 10 s + reaper).
        deadline = killed_at + 30
        while True:
            _, _, job = second.get_job(long_job["id"])
            if job["attempts"] >= 2 and job["status"] in ("running", "succeeded"):
                break
            self.assertLess(time.monotonic(), deadline,
                            "not run again within 30 s of the kill: %s" % harness.brief(job))
            time.sleep(0.1)
        print("killed replica's job claimed again %.1f s after the kill"
              % (time.monotonic() - killed_at))

        done = second.wait_finished(other_job["id"], timeout=120)
        self.assertEqual(done["status"], "succeeded", harness.brief(done))
        self.assertEqual(done["attempts"], 1, "the survivor's own job was never taken from it")
        other_trail = trail(second, other_job["id"])
        self.assertEqual(other_trail[:2], ["queued", "running"])
        self.assertNotIn("queued", other_trail[1:], "never requeued: %s" % other_trail)
        self.assertEqual(other_trail[-1], "succeeded")

        done = second.wait_finished(long_job["id"], timeout=180)
        self.assertEqual(done["status"], "succeeded", harness.brief(done))
        self.assertEqual(done["attempts"], 2)
        long_trail = trail(second, long_job["id"])
        self.assertEqual(long_trail.count("queued"), 2,
                         "queued once, requeued once: %s" % long_trail)
        # The survivor logs "job finished" just after the store says so: wait for the lines.
        expected = sorted([long_job["id"], other_job["id"]])
        deadline = time.monotonic() + 10
        while True:
            finished = sorted(json.loads(line)["job"] for line in list(second.log)
                              if '"job finished"' in line)
            if finished == expected or time.monotonic() > deadline:
                break
            time.sleep(0.05)
        self.assertEqual(finished, expected, "each job finished once, on the survivor")
        self.check_plan(big_order("PO-replica-long", units=150000, seconds=20), done["result"])


if __name__ == "__main__":
    unittest.main()
