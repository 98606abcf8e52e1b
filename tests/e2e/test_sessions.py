"""The live-cell session API against the real binary: create, arrivals to a placement and to
null, bin close, GET, retries, kill -9 and restart on the same database (GET shows the same, the
next arrival continues from the replayed plan), the problems, and that the plan so far passes
`jampacker check` at every stage."""

import json
import threading
import unittest

import harness
from harness import validate


def catalogue(a=3, b=2):
    """A 10 x 10 x 10 cm tote: two units of A (10 x 10 x 5, upright) fill it; B is 4 x 4 x 4."""
    return {"order_id": "CELL-1", "units": "cm",
            "bin": {"size": [10, 10, 10], "max_weight": 100},
            "items": [{"sku": "A", "size": [10, 10, 5], "quantity": a, "rotation": "upright",
                       "weight": 1.5, "pick_class": 1},
                      {"sku": "B", "size": [4, 4, 4], "quantity": b, "weight": 0.5}]}


class SessionsTest(harness.ServerTestCase):

    def create(self, server, body=None):
        body = body or catalogue()
        status, headers, doc = server.json_request("POST", "/v1/sessions", body)
        self.assertEqual(status, 201, doc)
        validate("Session", doc)
        self.assertEqual(headers["location"], "/v1/sessions/" + doc["id"])
        return doc["id"]

    def arrive(self, server, sid, body, headers=None):
        return server.json_request("POST", "/v1/sessions/%s/arrivals" % sid, body, headers)

    def placed(self, server, sid, sku, **extra):
        status, _, doc = self.arrive(server, sid, dict(sku=sku, **extra))
        self.assertEqual(status, 200, doc)
        validate("ArrivalResult", doc)
        self.assertIsNotNone(doc["placement"], doc)
        return doc["placement"]

    def session(self, server, sid, order=None):
        status, _, doc = server.json_request("GET", "/v1/sessions/" + sid)
        self.assertEqual(status, 200, doc)
        validate("Session", doc)
        self.check_plan(order or catalogue(), doc["plan"])
        return doc

    def problem(self, status, doc, code, slug, pointer=None):
        self.assertEqual(status, code, doc)
        validate("Problem", doc)
        self.assertEqual(doc["type"], "urn:jampacker:problem:" + slug, doc)
        if pointer is not None:
            self.assertIn(pointer, [e["pointer"] for e in doc.get("errors", [])], doc)

    def test_a_cell_session_survives_kill_9_and_continues(self):
        server = self.start_server()
        sid = self.create(server)
        first = self.placed(server, sid, "A", lookahead=["A"])
        self.assertEqual((first["bin"], first["sequence"], first["arrival"]), (0, 0, 0))
        second = self.placed(server, sid, "A", arrival=1)
        self.assertEqual((second["bin"], second["sequence"]), (0, 1))
        self.assertEqual(second["position"][2], 5)
        # The tote is full: null, nothing used up.
        status, _, full = self.arrive(server, sid, {"sku": "B"})
        self.assertEqual(status, 200, full)
        validate("ArrivalResult", full)
        self.assertIsNone(full["placement"])
        self.assertIn("bins/close", full["reason"])
        status, _, closed = server.json_request("POST", "/v1/sessions/%s/bins/close" % sid)
        self.assertEqual(status, 200, closed)
        validate("Session", closed)
        self.assertIsNone(closed["open_bin"])
        third = self.placed(server, sid, "B", arrival=2)
        self.assertEqual((third["bin"], third["sequence"]), (1, 0))
        before = self.session(server, sid)
        self.assertEqual(before["arrivals"], 3)
        self.assertEqual({r["sku"]: r["quantity"] for r in before["remaining"]}, {"A": 1, "B": 1})
        self.assertEqual(len(before["plan"]["bins"]), 2)

        server.kill()  # kill -9: every answered arrival was durable before its answer
        restarted = self.start_server()
        after = self.session(restarted, sid)
        self.assertEqual(after, before)
        # A retry of an arrival answered before the crash gets the same answer, places nothing.
        status, headers, retry = self.arrive(restarted, sid, {"sku": "B", "arrival": 2})
        self.assertEqual(status, 200, retry)
        self.assertEqual(retry["placement"], third)
        self.assertEqual(headers.get("idempotency-replayed"), "true")
        # The replayed planner knows bin 1: the next B goes there, beside or on the first.
        fourth = self.placed(restarted, sid, "B", arrival=3)
        self.assertEqual((fourth["bin"], fourth["sequence"]), (1, 1))
        box = lambda p: [(p["position"][a], p["position"][a] + p["size"][a]) for a in range(3)]
        overlap = all(lo1 < hi2 and lo2 < hi1
                      for (lo1, hi1), (lo2, hi2) in zip(box(third), box(fourth)))
        self.assertFalse(overlap, (third, fourth))
        # A (10 x 10) cannot stand on two 4 x 4 cubes: null again, then a third bin.
        status, _, doc = self.arrive(restarted, sid, {"sku": "A"})
        self.assertEqual((status, doc["placement"]), (200, None), doc)
        status, _, doc = restarted.json_request("POST", "/v1/sessions/%s/bins/close" % sid, {})
        self.assertEqual(status, 200, doc)
        last = self.placed(restarted, sid, "A")
        self.assertEqual((last["bin"], last["sequence"], last["arrival"]), (2, 0, 4))
        done = self.session(restarted, sid)
        self.assertEqual(done["state"], "closed")
        self.assertEqual(done["remaining_units"], 0)
        self.assertEqual(done["plan"]["unpacked"], [])
        status, _, doc = self.arrive(restarted, sid, {"sku": "A"})
        self.problem(status, doc, 409, "session-closed")

        status, _, _ = restarted.request("DELETE", "/v1/sessions/" + sid)
        self.assertEqual(status, 204)
        status, _, doc = restarted.json_request("GET", "/v1/sessions/" + sid)
        self.problem(status, doc, 404, "not-found")

    def test_idempotency_key_retries_and_concurrent_arrivals(self):
        server = self.start_server()
        big = {"units": "cm", "bin": {"size": [40, 40, 40]},
               "items": [{"sku": "B", "size": [4, 4, 4], "quantity": 12, "weight": 0.5}]}
        sid = self.create(server, big)
        key = {"Idempotency-Key": "cell-3-unit-0"}
        status, _, one = self.arrive(server, sid, {"sku": "B"}, key)
        self.assertEqual(status, 200, one)
        status, headers, again = self.arrive(server, sid, {"sku": "B"}, key)
        self.assertEqual((status, again), (200, one))
        self.assertEqual(headers.get("idempotency-replayed"), "true")
        # Eleven at once: serialised, eleven distinct places, one per unit.
        results = [None] * 11

        def post(i):
            results[i] = self.arrive(server, sid, {"sku": "B"})

        threads = [threading.Thread(target=post, args=(i,)) for i in range(11)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(60)
        self.assertEqual([r[0] for r in results], [200] * 11, results)
        arrivals = sorted(r[2]["placement"]["arrival"] for r in results)
        self.assertEqual(arrivals, list(range(1, 12)))
        doc = self.session(server, sid, big)
        self.assertEqual(doc["arrivals"], 12)
        self.assertEqual(doc["state"], "closed")
        positions = {json.dumps(p["position"]) for p in doc["plan"]["bins"][0]["placements"]}
        self.assertEqual(len(positions), 12)

    def test_the_openapi_example_opens_a_session(self):
        server = self.start_server()
        example = harness.openapi_spec()["components"]["examples"]["SessionCatalogue"]["value"]
        sid = self.create(server, example)
        placement = self.placed(server, sid, "B", lookahead=["A"])
        self.assertEqual(placement["size"], [10, 10, 10])
        self.session(server, sid, example)

    def test_problems_name_the_field(self):
        server = self.start_server(extra=["--max-sessions", "2"])
        too_big = catalogue()
        too_big["items"][1]["size"] = [11, 4, 4]
        too_big["items"][1]["rotation"] = "upright"
        status, _, doc = server.json_request("POST", "/v1/sessions", too_big)
        self.problem(status, doc, 422, "validation", "/items/1/size")
        status, _, doc = server.json_request("POST", "/v1/sessions",
                                             dict(catalogue(), planner="jampack"))
        self.problem(status, doc, 422, "validation", "/planner")
        for option, value in (("buffer", 0.1), ("cell", "kr120r2500pro")):
            status, _, doc = server.json_request("POST", "/v1/sessions",
                                                 dict(catalogue(), options={option: value}))
            self.problem(status, doc, 422, "validation", "/options/" + option)
        status, _, doc = server.json_request("POST", "/v1/sessions", {"bin": {"size": [1, 1, 1]}})
        self.problem(status, doc, 422, "validation", "/items")
        status, _, doc = server.json_request("POST", "/v1/sessions", "{\"bin\":")
        self.problem(status, doc, 400, "malformed-json")

        sid = self.create(server, catalogue(a=1))
        status, _, doc = self.arrive(server, sid, {"sku": "Z"})
        self.problem(status, doc, 422, "validation", "/sku")
        status, _, doc = self.arrive(server, sid, {"sku": "A", "lookahead": ["B", "nope"]})
        self.problem(status, doc, 422, "validation", "/lookahead/1")
        status, _, doc = self.arrive(server, sid, {"sku": "A", "lookahead": ["B"] * 11})
        self.problem(status, doc, 422, "validation", "/lookahead")
        status, _, doc = self.arrive(server, sid, {"sku": "A", "arrival": 4})
        self.problem(status, doc, 409, "arrival-mismatch", "/arrival")
        self.placed(server, sid, "A")
        status, _, doc = self.arrive(server, sid, {"sku": "A"})
        self.problem(status, doc, 409, "catalogue-exhausted", "/sku")
        status, _, doc = self.arrive(server, sid, {"sku": "B", "arrival": 0})
        self.problem(status, doc, 409, "arrival-mismatch", "/sku")
        status, _, doc = self.arrive(server, "s" + "0" * 32, {"sku": "A"})
        self.problem(status, doc, 404, "not-found")
        status, _, doc = server.json_request("GET", "/v1/sessions/%s/arrivals" % sid)
        self.problem(status, doc, 405, "method-not-allowed")

        # --max-sessions 2: the third open session waits for one to close.
        self.create(server)
        status, headers, doc = server.json_request("POST", "/v1/sessions", catalogue())
        self.problem(status, doc, 503, "sessions-full")
        self.assertEqual(headers.get("retry-after"), "1")
        status, _, doc = server.json_request("POST", "/v1/sessions/%s/bins/close" % sid,
                                             {"end_session": True})
        self.assertEqual(status, 200, doc)
        self.assertEqual(doc["state"], "closed")
        self.create(server)

        status, _, metrics = server.request("GET", "/metrics")
        self.assertIn(b'route="/v1/sessions/{id}/arrivals"', metrics)


if __name__ == "__main__":
    unittest.main()
