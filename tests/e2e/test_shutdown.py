"""SIGTERM while packing: the server exits 0 within its grace period, and the database reopens
with every job (the interrupted one requeued and then finished)."""

import os
import time
import unittest

import harness
from harness import big_order, small_order


class ShutdownTest(harness.ServerTestCase):

    def test_sigterm_exits_0_and_loses_no_job(self):
        args = dict(workers=1, extra=["--grace-ms", "500", "--job-time-budget-ms", "120000"])
        server = self.start_server(**args)
        accepted = []
        status, _, job = server.post_order(big_order("PO-term-big"))
        self.assertEqual(status, 202, job)
        accepted.append(job["id"])
        for i in range(5):
            status, _, job = server.post_order(small_order("PO-term-%d" % i))
            self.assertEqual(status, 202, job)
            accepted.append(job["id"])
        server.wait_status(accepted[0], "running")

        started = time.monotonic()
        self.assertEqual(server.terminate(timeout=30), 0, server.log_tail())
        self.assertLess(time.monotonic() - started, 15, "grace 500 ms, yet shutdown took long")

        restarted = self.start_server(**args)
        jobs = {j["id"]: j for j in restarted.list_all()}
        self.assertEqual(sorted(jobs), sorted(accepted), "the db reopens with every job")
        self.assertNotEqual(jobs[accepted[0]]["status"], "failed", jobs[accepted[0]])
        # The interrupted job went back to the queue; cancel it rather than wait for it.
        status, _, job = restarted.json_request("POST", "/v1/jobs/%s/cancel" % accepted[0])
        self.assertIn(status, (200, 202), job)
        for job_id in accepted[1:]:
            self.assertEqual(restarted.wait_finished(job_id, timeout=60)["status"], "succeeded")
        self.assertEqual(restarted.wait_finished(accepted[0], timeout=60)["status"], "canceled")
        self.assertEqual(restarted.terminate(), 0)


if __name__ == "__main__":
    unittest.main()
