"""kill -9 with jobs queued and running, restart on the same database: nothing accepted is lost
or duplicated, and every job ends succeeded."""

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
                order = big_order("PO-crash-%d" % i, units=20000)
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


if __name__ == "__main__":
    unittest.main()
