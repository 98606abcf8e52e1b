"""Issue 8's order and plan contract against the real server: the stability options are accepted
and reported, every bad value is a 422 problem+json naming its field (exit 2 from the CLI).

Structure and validation only: what the planners guarantee at each level is tested in core/ and
by the checker (`jampacker check` below runs it on every plan)."""

import copy
import json
import os
import subprocess
import unittest

import harness
from harness import validate

PROBLEM = "urn:jampacker:problem:"


def stability_order(order_id="PO-stab"):
    """examples/stability.json: the fields of issue 8, on a pallet."""
    with open(os.path.join(harness.SOURCE_DIR, "examples", "stability.json")) as f:
        order = json.load(f)
    order["order_id"] = order_id
    return order


def with_path(order, path, value):
    """A copy of `order` with the member at `path` (a list of keys and indices) set to value."""
    out = copy.deepcopy(order)
    node = out
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return out


# (name, path of the bad member, bad value, JSON pointer expected)
BAD_VALUES = [
    ("unknown level", ["options", "stability"], "physics", "/options/stability"),
    ("level not a string", ["options", "stability"], 2, "/options/stability"),
    ("negative com_margin", ["options", "com_margin"], -1, "/options/com_margin"),
    ("com_margin above 1000 mm", ["options", "com_margin"], 1000.5, "/options/com_margin"),
    ("zero friction", ["options", "friction"], 0, "/options/friction"),
    ("friction above 2", ["options", "friction"], 2.5, "/options/friction"),
    ("negative lateral_g", ["options", "lateral_g"], -0.1, "/options/lateral_g"),
    ("lateral_g above 1", ["options", "lateral_g"], 1.5, "/options/lateral_g"),
    ("simulate not a boolean", ["options", "simulate"], "yes", "/options/simulate"),
    ("shake_g above 1", ["options", "shake_g"], 1.2, "/options/shake_g"),
    ("pick_class 0", ["items", 0, "pick_class"], 0, "/items/0/pick_class"),
    ("pick_class 6", ["items", 1, "pick_class"], 6, "/items/1/pick_class"),
    ("pick_class fractional", ["items", 0, "pick_class"], 1.5, "/items/0/pick_class"),
    ("negative max_load", ["items", 0, "max_load"], -5, "/items/0/max_load"),
    ("stackable not a boolean", ["items", 1, "stackable"], 0, "/items/1/stackable"),
    ("walls not a boolean", ["bin", "walls"], "open", "/bin/walls"),
    ("cog_window not an object", ["bin", "cog_window"], [1, 2], "/bin/cog_window"),
    ("cog_window x reversed", ["bin", "cog_window", "x"], [700, 500], "/bin/cog_window/x"),
    ("cog_window y outside the bin", ["bin", "cog_window", "y"], [300, 900], "/bin/cog_window/y/1"),
    ("cog_window x empty on the grid", ["bin", "cog_window", "x"], [500.2, 500.8],
     "/bin/cog_window/x"),
    ("cog_window height fraction 0", ["bin", "cog_window", "max_height_fraction"], 0,
     "/bin/cog_window/max_height_fraction"),
]


# Those of BAD_VALUES that the Order schema can state (not lo <= hi, the bin's extent or the grid).
SCHEMA_REJECTS = {"unknown level", "level not a string", "negative com_margin",
                  "com_margin above 1000 mm", "zero friction", "friction above 2",
                  "negative lateral_g", "lateral_g above 1", "simulate not a boolean",
                  "shake_g above 1", "pick_class 0", "pick_class 6", "pick_class fractional",
                  "negative max_load", "stackable not a boolean", "walls not a boolean",
                  "cog_window not an object", "cog_window height fraction 0"}


class StabilitySchemaTest(unittest.TestCase):

    def test_the_schema_accepts_the_example_and_states_the_bounds(self):
        order = stability_order()
        validate("Order", order)
        names = {name for name, _, _, _ in BAD_VALUES}
        self.assertTrue(SCHEMA_REJECTS <= names, SCHEMA_REJECTS - names)
        for name, path, value, _ in BAD_VALUES:
            if name in SCHEMA_REJECTS:
                with self.subTest(name):
                    with self.assertRaises(AssertionError):
                        validate("Order", with_path(order, path, value))


class StabilityContractTest(harness.ServerTestCase):

    def setUp(self):
        super().setUp()
        self.server = self.start_server()

    def test_a_com_order_gets_a_plan_with_the_stability_figures(self):
        order = stability_order("PO-com")
        self.assertEqual(order["options"]["stability"], "com")
        status, _, job = self.server.post_order(order)
        self.assertEqual(status, 202, job)
        done = self.server.wait_finished(job["id"])
        self.assertEqual(done["status"], "succeeded", done)
        validate("Job", done)  # the plan against the spec's Plan schema
        plan = done["result"]
        self.assertEqual(plan["stability"]["level"], "com")
        self.assertEqual(plan["stability"]["com_margin"], order["options"]["com_margin"])
        self.assertEqual(plan["stability"]["friction"], order["options"]["friction"])
        self.assertEqual(plan["stability"]["lateral_g"], order["options"]["lateral_g"])
        self.assertIsInstance(plan["stability"]["lp_solves"], int)
        self.assertGreaterEqual(plan["stability"]["lp_ms"], 0)
        units = sum(item.get("quantity", 1) for item in order["items"])
        self.assertEqual(plan["stats"]["units"], units)
        self.assertGreater(plan["stats"]["placed"], 0)
        for bin_ in plan["bins"]:
            self.assertEqual(len(bin_["cog"]), 3)
            for c, extent in zip(bin_["cog"], bin_["size"]):
                self.assertTrue(0 <= c <= extent, bin_["cog"])
            for p in bin_["placements"]:
                self.assertIn("support", p)
                # A number, or null for a unit touching nothing below.
                self.assertIn("com_margin", p)
                margin = p["com_margin"]
                self.assertTrue(margin is None or isinstance(margin, (int, float)), p)
                self.assertGreaterEqual(p["load"], 0)
        self.check_plan(order, plan)
        self.assert_rules_hold(order, plan)

    def assert_rules_hold(self, order, plan):
        """The outcome, from the plan's own figures: margins, loads, pick classes, stackable,
        the CoG window (the server's checker verified all of it on its own code path too)."""
        items = {item["sku"]: item for item in order["items"]}
        options, window = order["options"], order["bin"].get("cog_window")
        for bin_ in plan["bins"]:
            placements = sorted(bin_["placements"], key=lambda p: p["sequence"])
            highest_class = 0
            for p in placements:
                item = items[p["sku"]]
                if options.get("stability", "support") != "support":
                    self.assertGreaterEqual(p["com_margin"], options.get("com_margin", 5) - 0.01, p)
                self.assertLessEqual(p["load"], item.get("max_load", float("inf")) + 0.001, p)
                if item.get("stackable", True) is False:
                    self.assertEqual(p["load"], 0, p)
                pick_class = item.get("pick_class", 0)
                if pick_class:
                    self.assertLess(highest_class, pick_class + 2, (p, highest_class))
                    highest_class = max(highest_class, pick_class)
            if window:
                x, y, z = bin_["cog"]
                self.assertTrue(window["x"][0] <= x <= window["x"][1], bin_["cog"])
                self.assertTrue(window["y"][0] <= y <= window["y"][1], bin_["cog"])
                top = max(p["position"][2] + p["size"][2] for p in placements)
                self.assertLessEqual(z, window.get("max_height_fraction", 1) * top + 1, bin_["cog"])

    def test_an_equilibrium_order_with_simulate_gets_the_physics_verdict(self):
        order = stability_order("PO-sim")
        order["options"].update({"stability": "equilibrium", "lateral_g": 0.2, "simulate": True,
                                 "shake_g": 0.2})
        status, _, job = self.server.post_order(order)
        self.assertEqual(status, 202, job)
        done = self.server.wait_finished(job["id"])
        self.assertEqual(done["status"], "succeeded", done)
        validate("Job", done)
        plan = done["result"]
        self.assertEqual(plan["stability"]["level"], "equilibrium")
        self.assertGreater(plan["stability"]["lp_solves"], 0)
        self.assert_rules_hold(order, plan)
        simulation = plan["simulation"]
        self.assertEqual(simulation["settings"]["shake_g"], 0.2)
        self.assertEqual(len(simulation["bins"]), len(plan["bins"]))
        for bin_, simulated in zip(plan["bins"], simulation["bins"]):
            self.assertEqual(len(simulated["units"]), len(bin_["placements"]))
            # Built for lateral_g 0.2: nothing moves settling, nor under the 0.2 g shake.
            self.assertEqual(simulated["settle"]["moved"], [], simulated["settle"])
            self.assertEqual(simulated["shake"]["moved"], [], simulated["shake"])
        self.check_plan(order, plan)

    def test_defaults_are_reported(self):
        order = harness.small_order("PO-default")
        status, _, job = self.server.post_order(order, headers={"Prefer": "wait=30"})
        if status == 202:
            job = self.server.wait_finished(job["id"])
        self.assertEqual(job["status"], "succeeded", job)
        validate("Job", job)
        self.assertEqual(job["result"]["stability"],
                         {"level": "support", "com_margin": 5, "friction": 0.5, "lateral_g": 0,
                          "lp_solves": job["result"]["stability"]["lp_solves"],
                          "lp_ms": job["result"]["stability"]["lp_ms"]})

    def test_bad_values_are_422_naming_the_field(self):
        base = stability_order("PO-bad")
        for name, path, value, pointer in BAD_VALUES:
            with self.subTest(name):
                status, headers, body = self.server.request(
                    "POST", "/v1/orders", json.dumps(with_path(base, path, value)).encode(),
                    headers={"Content-Type": "application/json"})
                self.assertEqual(status, 422, body)
                self.assertTrue(headers["content-type"].startswith("application/problem+json"),
                                headers)
                problem = json.loads(body)
                validate("Problem", problem)
                self.assertEqual(problem["type"], PROBLEM + "validation")
                pointers = [e["pointer"] for e in problem["errors"]]
                self.assertEqual(pointers, [pointer], problem)

    def test_the_cli_exits_2_naming_the_field(self):
        order = with_path(stability_order(), ["options", "stability"], "rigid")
        path = os.path.join(self.tmp, "bad.json")
        with open(path, "w") as f:
            json.dump(order, f)
        run = subprocess.run([harness.BINARY, "pack", path], capture_output=True, timeout=60)
        self.assertEqual(run.returncode, 2, run.stderr)
        self.assertIn(b"/options/stability: must be one of support, com, equilibrium", run.stderr)


if __name__ == "__main__":
    unittest.main()
