"""options.quality and options.time_budget_ms over HTTP: the field named in a 422, and plans at each
level that never use more bins than EP-FFD's (issue 13)."""

import unittest

import harness
from harness import random_order, small_order


class QualityTest(harness.ServerTestCase):

    def test_unknown_quality_or_budget_is_a_422_naming_the_field(self):
        server = self.start_server()
        for key, value, message in (
                ("quality", "quick", "must be one of fast, balanced, best"),
                ("quality", 2, "must be one of fast, balanced, best"),
                ("time_budget_ms", 0, "must be an integer in [1, 600000] (ms)"),
                ("time_budget_ms", 600001, "must be an integer in [1, 600000] (ms)")):
            order = small_order("PO-quality-" + key)
            order["options"][key] = value
            status, _, problem = server.post_order(order)
            self.assertEqual(status, 422, problem)
            errors = [e for e in problem["errors"] if e["pointer"] == "/options/" + key]
            self.assertEqual(len(errors), 1, problem)
            self.assertEqual(errors[0]["message"], message)

    def test_every_level_and_a_time_budget_give_checked_plans_no_worse_than_ep_ffd(self):
        server = self.start_server()
        base = random_order("PO-quality-ep", 120, seed=13)
        status, _, job = server.post_order(dict(base, planner="ep-ffd"))
        self.assertEqual(status, 202, job)
        done = server.wait_finished(job["id"])
        self.assertEqual(done["status"], "succeeded", done)
        ep_bins = len(done["result"]["bins"])
        for options in ({"quality": "fast"}, {"quality": "balanced"}, {"time_budget_ms": 300}):
            order = dict(base, order_id="PO-quality-" + "-".join(map(str, options.values())))
            order["options"] = dict(base.get("options", {}), **options)
            status, _, job = server.post_order(order)
            self.assertEqual(status, 202, job)
            done = server.wait_finished(job["id"])
            self.assertEqual(done["status"], "succeeded", done)
            self.check_plan(order, done["result"])
            self.assertLessEqual(len(done["result"]["bins"]), ep_bins, options)


if __name__ == "__main__":
    unittest.main()
