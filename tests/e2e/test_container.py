"""Issue 13's container-loading fields against the real server: items[].allowed_vertical and
options.objective max_volume (one bin, the rest unpacked with a reason); bad values are 422
problem+json naming the field. What the search finds is tested in core/ (max_volume_test)."""

import json
import unittest

import harness
from harness import validate

PROBLEM = "urn:jampacker:problem:"


def container_order(order_id="PO-container"):
    """A 1 m cube bin: a 60 cm cube that blocks every column, and four 50 x 50 x 100 cm columns
    that fill the bin exactly (the known best fill: 100 %, the cube left out)."""
    return {"order_id": order_id, "units": "cm", "planner": "jampack",
            "bin": {"size": [100, 100, 100]},
            "items": [{"sku": "cube", "size": [60, 60, 60], "quantity": 1},
                      {"sku": "column", "size": [50, 50, 100], "quantity": 4,
                       "allowed_vertical": ["z", "x"]}],
            "options": {"objective": "max_volume", "min_support": 0.75}}


class ContainerTest(harness.ServerTestCase):

    def setUp(self):
        super().setUp()
        self.server = self.start_server()

    def finished(self, order):
        status, _, job = self.server.post_order(order)
        self.assertEqual(status, 202, job)
        done = self.server.wait_finished(job["id"])
        self.assertEqual(done["status"], "succeeded", done)
        validate("Job", done)
        return done["result"]

    def test_max_volume_fills_one_bin_and_reports_what_is_left(self):
        order = container_order()
        validate("Order", order)
        plan = self.finished(order)
        self.assertEqual(len(plan["bins"]), 1, plan["bins"])
        placed = plan["bins"][0]["placements"]
        self.assertEqual(sorted(p["sku"] for p in placed), ["column"] * 4)
        self.assertEqual(len(plan["unpacked"]), 1, plan["unpacked"])
        left = plan["unpacked"][0]
        self.assertEqual((left["sku"], left["quantity"]), ("cube", 1))
        self.assertIn("max_volume", left["reason"])
        self.check_plan(order, plan)

    def test_allowed_vertical_keeps_the_listed_axes_vertical(self):
        order = {"order_id": "PO-slabs", "units": "mm", "bin": {"size": [400, 400, 400]},
                 "items": [{"sku": "slab", "size": [50, 100, 200], "quantity": 20,
                            "allowed_vertical": ["x"]}]}
        validate("Order", order)
        plan = self.finished(order)
        heights = {p["size"][2] for b in plan["bins"] for p in b["placements"]}
        self.assertEqual(heights, {50}, heights)
        self.check_plan(order, plan)

    def test_bad_values_are_422_naming_the_field(self):
        cases = [
            ("empty set", ["items", 1, "allowed_vertical"], [], "/items/1/allowed_vertical"),
            ("unknown axis", ["items", 1, "allowed_vertical"], ["w"], "/items/1/allowed_vertical"),
            ("with rotation none", ["items", 1, "rotation"], "none", "/items/1/allowed_vertical"),
            ("unknown objective", ["options", "objective"], "max_weight", "/options/objective"),
            ("planner without it", ["planner"], "layered", "/options/objective"),
        ]
        for name, path, value, pointer in cases:
            with self.subTest(name):
                order = container_order("PO-bad")
                node = order
                for key in path[:-1]:
                    node = node[key]
                node[path[-1]] = value
                status, headers, body = self.server.request(
                    "POST", "/v1/orders", json.dumps(order).encode(),
                    headers={"Content-Type": "application/json"})
                self.assertEqual(status, 422, body)
                self.assertTrue(headers["content-type"].startswith("application/problem+json"))
                problem = json.loads(body)
                validate("Problem", problem)
                self.assertEqual(problem["type"], PROBLEM + "validation")
                self.assertIn(pointer, [e["pointer"] for e in problem["errors"]], problem)


if __name__ == "__main__":
    unittest.main()
