"""Hostile and malformed requests: each gets the contract's problem document, and the server
keeps answering /healthz afterwards."""

import json
import time
import unittest

import harness
from harness import parse_raw_response, raw_exchange, small_order, validate

PROBLEM = "urn:jampacker:problem:"


def with_item(**fields):
    order = small_order("PO-hostile")
    order["items"][0].update(fields)
    return order


def with_bin(**fields):
    order = small_order("PO-hostile")
    order["bin"].update(fields)
    return order


def raw_order(text_for_first_size):
    """An order whose first item size is the given raw JSON text (e.g. NaN, not expressible in json.dumps)."""
    order = json.dumps(small_order("PO-raw"))
    return order.replace("[400, 300, 200]", text_for_first_size, 1)


def deep_json(levels):
    inner = "[" * levels + "]" * levels
    order = small_order("PO-deep")
    return json.dumps(order)[:-1] + ', "nested": ' + inner + "}"


# (name, method, path, headers, body, status, problem slug, JSON pointer expected in errors)
CASES = [
    ("not json", "POST", "/v1/orders", {}, "{this is not json", 400, "malformed-json", None),
    ("truncated json", "POST", "/v1/orders", {}, json.dumps(small_order())[:-7], 400, "malformed-json", None),
    ("empty body", "POST", "/v1/orders", {}, "", 400, "malformed-json", None),
    ("invalid utf-8", "POST", "/v1/orders", {},
     json.dumps(small_order()).encode().replace(b'"A"', b'"\xff\xfe"'), 400, "malformed-json", None),
    ("text/plain", "POST", "/v1/orders", {"Content-Type": "text/plain"}, json.dumps(small_order()),
     415, "unsupported-media-type", None),
    ("form content type", "POST", "/v1/orders", {"Content-Type": "application/x-www-form-urlencoded"},
     "a=1", 415, "unsupported-media-type", None),
    ("top level array", "POST", "/v1/orders", {}, "[1, 2, 3]", 422, "validation", ""),
    ("items is a string", "POST", "/v1/orders", {}, dict(small_order(), items="lots"), 422, "validation", "/items"),
    ("no items", "POST", "/v1/orders", {}, dict(small_order(), items=[]), 422, "validation", "/items"),
    ("missing bin", "POST", "/v1/orders", {}, {"items": small_order()["items"]}, 422, "validation", "/bin"),
    ("sizes as strings", "POST", "/v1/orders", {}, with_item(size=["400", "300", "200"]),
     422, "validation", "/items/0/size/0"),
    ("size NaN token", "POST", "/v1/orders", {}, raw_order("[NaN, 300, 200]"), 400, "malformed-json", None),
    ("size Infinity token", "POST", "/v1/orders", {}, raw_order("[Infinity, 300, 200]"), 400, "malformed-json", None),
    ("size NaN string", "POST", "/v1/orders", {}, with_item(size=["NaN", 300, 200]), 422, "validation", "/items/0/size/0"),
    ("size 1e308", "POST", "/v1/orders", {}, with_item(size=[1e308, 300, 200]), 422, "validation", "/items/0/size/0"),
    ("size above 1e6", "POST", "/v1/orders", {}, with_bin(size=[1200, 1000001, 1000]), 422, "validation", "/bin/size/1"),
    ("negative dimension", "POST", "/v1/orders", {}, with_bin(size=[1200, -800, 1000]), 422, "validation", "/bin/size/1"),
    ("zero dimension", "POST", "/v1/orders", {}, with_item(size=[400, 300, 0]), 422, "validation", "/items/0/size/2"),
    ("two dimensions", "POST", "/v1/orders", {}, with_item(size=[400, 300]), 422, "validation", "/items/0/size"),
    ("null size", "POST", "/v1/orders", {}, with_item(size=None), 422, "validation", "/items/0/size"),
    ("quantity zero", "POST", "/v1/orders", {}, with_item(quantity=0), 422, "validation", "/items/0/quantity"),
    ("quantity fractional", "POST", "/v1/orders", {}, with_item(quantity=1.5), 422, "validation", "/items/0/quantity"),
    ("quantity as string", "POST", "/v1/orders", {}, with_item(quantity="3"), 422, "validation", "/items/0/quantity"),
    ("too many units", "POST", "/v1/orders", {}, with_item(quantity=200001), 422, "validation", "/items/0/quantity"),
    ("too many units in all", "POST", "/v1/orders", {},
     dict(small_order(), items=[{"sku": "X%d" % i, "size": [10, 10, 10], "quantity": 50000} for i in range(5)]),
     422, "validation", "/items"),
    ("too many item lines", "POST", "/v1/orders", {},
     dict(small_order(), items=[{"sku": "L%d" % i, "size": [10, 10, 10]} for i in range(10001)]),
     422, "validation", "/items"),
    ("negative weight", "POST", "/v1/orders", {}, with_item(weight=-1), 422, "validation", "/items/0/weight"),
    ("unknown rotation", "POST", "/v1/orders", {}, with_item(rotation="sideways"), 422, "validation", "/items/0/rotation"),
    ("unknown planner", "POST", "/v1/orders", {}, dict(small_order(), planner="magic"), 422, "validation", "/planner"),
    ("unknown units", "POST", "/v1/orders", {}, dict(small_order(), units="furlong"), 422, "validation", "/units"),
    ("min_support above 1", "POST", "/v1/orders", {}, dict(small_order(), options={"min_support": 1.5}),
     422, "validation", "/options/min_support"),
    ("keep_order not bool", "POST", "/v1/orders", {}, dict(small_order(), options={"keep_order": "yes"}),
     422, "validation", "/options/keep_order"),
    ("sku not a string", "POST", "/v1/orders", {}, with_item(sku=12), 422, "validation", "/items/0/sku"),
    ("deeply nested json", "POST", "/v1/orders", {}, deep_json(100000), 422, "validation", ""),
    ("unknown job id", "GET", "/v1/jobs/j000000000000000000000000", {}, None, 404, "not-found", None),
    ("garbage job id", "GET", "/v1/jobs/..%2F..%2Fetc%2Fpasswd", {}, None, 404, "not-found", None),
    ("cancel unknown job", "POST", "/v1/jobs/j000000000000000000000000/cancel", {}, None, 404, "not-found", None),
    ("delete unknown job", "DELETE", "/v1/jobs/nope", {}, None, 404, "not-found", None),
    ("bad page token", "GET", "/v1/jobs?page_token=%21%21garbage%21%21", {}, None, 400, "bad-request", "/query/page_token"),
    ("limit zero", "GET", "/v1/jobs?limit=0", {}, None, 400, "bad-request", "/query/limit"),
    ("limit too big", "GET", "/v1/jobs?limit=101", {}, None, 400, "bad-request", "/query/limit"),
    ("limit not a number", "GET", "/v1/jobs?limit=ten", {}, None, 400, "bad-request", "/query/limit"),
    ("unknown status filter", "GET", "/v1/jobs?status=done", {}, None, 400, "bad-request", "/query/status"),
    ("idempotency key too long", "POST", "/v1/orders", {"Idempotency-Key": "k" * 256}, small_order(),
     400, "bad-request", None),
    ("unknown route", "GET", "/v1/nothing-here", {}, None, 404, "not-found", None),
    ("root", "GET", "/", {}, None, 404, "not-found", None),
]

# (path, method, methods that Allow must list)
WRONG_METHODS = [
    ("/v1/orders", "GET", {"POST"}),
    ("/v1/jobs/j000000000000000000000000", "PUT", {"GET", "DELETE"}),
    ("/v1/jobs/j000000000000000000000000/cancel", "GET", {"POST"}),
    ("/v1/jobs", "POST", {"GET"}),
    ("/healthz", "DELETE", {"GET"}),
]


class HostileTest(harness.ServerTestCase):

    def setUp(self):
        super().setUp()
        # The default body limit; a short header timeout keeps the slow-headers case fast.
        self.server = self.start_server(extra=["--max-body-bytes", "8388608", "--header-timeout-ms", "1000"])

    def assert_problem(self, name, status, headers, body, want_status, slug, pointer=None):
        self.assertEqual(status, want_status, "%s: %s %r" % (name, status, body[:300]))
        self.assertTrue(headers.get("content-type", "").startswith("application/problem+json"),
                        "%s: content type %r" % (name, headers.get("content-type")))
        problem = json.loads(body)
        validate("Problem", problem)
        self.assertEqual(problem["type"], PROBLEM + slug, name)
        self.assertEqual(problem["status"], want_status, name)
        self.assertIsInstance(problem["title"], str)
        self.assertTrue(problem["title"], name)
        self.assertTrue(headers.get("x-request-id"), name)
        if pointer is not None:
            pointers = [e["pointer"] for e in problem.get("errors", [])]
            self.assertIn(pointer, pointers, "%s: errors %s" % (name, problem.get("errors")))
        return problem

    def test_malformed_requests(self):
        self.assertGreaterEqual(len(CASES) + len(WRONG_METHODS) + 4, 20)
        for name, method, path, headers, body, want, slug, pointer in CASES:
            with self.subTest(name):
                status, hdrs, data = self.server.request(method, path, body, headers)
                self.assert_problem(name, status, hdrs, data, want, slug, pointer)
                self.assertTrue(self.server.healthy(), "%s: /healthz stopped answering" % name)

    def test_wrong_method_answers_405_with_allow(self):
        for path, method, allowed in WRONG_METHODS:
            with self.subTest(path=path, method=method):
                status, hdrs, data = self.server.request(method, path)
                self.assert_problem("%s %s" % (method, path), status, hdrs, data, 405, "method-not-allowed")
                listed = {m.strip() for m in hdrs.get("allow", "").split(",") if m.strip()}
                self.assertTrue(allowed <= listed, "Allow %r lacks %s" % (hdrs.get("allow"), allowed))
                self.assertNotIn(method, listed)
                self.assertTrue(self.server.healthy())

    def test_content_type_parameters_are_allowed(self):
        status, _, job = self.server.post_order(small_order("PO-charset"),
                                                headers={"Content-Type": "application/json; charset=utf-8"})
        self.assertEqual(status, 202, job)

    def test_unknown_fields_of_any_type_are_ignored(self):
        order = small_order("PO-unknown")
        order["colour"] = {"deep": [1, "x", None, {"y": [True]}]}
        order["items"][0]["fragile"] = ["very", 3]
        order["bin"]["material"] = 7
        order["options"]["magic"] = None
        status, _, job = self.server.post_order(order, headers={"Prefer": "wait=10"})
        self.assertEqual(status, 200, job)
        self.assertEqual(job["status"], "succeeded")
        self.check_plan(small_order("PO-unknown"), job["result"])

    def test_oversized_body_with_content_length_is_refused_quickly(self):
        size = 100 * 1024 * 1024
        head = ("POST /v1/orders HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                "Content-Length: %d\r\n\r\n" % size).encode()

        def stream():  # at most 16 MiB of the 100 MiB: the answer must come long before
            for _ in range(256):
                yield b"[" * 65536

        started = time.monotonic()
        data = raw_exchange(self.server.port, head, read_timeout=10, send_in_thread=stream)
        elapsed = time.monotonic() - started
        self.assertTrue(data, "no answer to a 100 MB body")
        status, hdrs, body = parse_raw_response(data)
        self.assert_problem("100 MB body", status, hdrs, body, 413, "body-too-large")
        self.assertLess(elapsed, 5, "413 must not wait for the body")
        self.assertTrue(self.server.healthy())

    def test_oversized_chunked_body_is_refused(self):
        head = (b"POST /v1/orders HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                b"Transfer-Encoding: chunked\r\n\r\n")
        chunk = b"%x\r\n%s\r\n" % (65536, b" " * 65536)

        def stream():  # 12 MiB in 64 KiB chunks, past the 8 MiB limit
            for _ in range(192):
                yield chunk
            yield b"0\r\n\r\n"

        data = raw_exchange(self.server.port, head, read_timeout=15, send_in_thread=stream)
        self.assertTrue(data, "no answer to an oversized chunked body")
        status, hdrs, body = parse_raw_response(data)
        self.assert_problem("chunked 12 MiB", status, hdrs, body, 413, "body-too-large")
        self.assertTrue(self.server.healthy())

    def test_slow_headers_are_cut_off(self):
        started = time.monotonic()
        data = raw_exchange(self.server.port, b"POST /v1/orders HTTP/1.1\r\nHost: 127.0.0.1\r\n", read_timeout=8)
        self.assertLess(time.monotonic() - started, 7, "--header-timeout-ms 1000 did not close the connection")
        self.assertTrue(self.server.healthy())
        del data  # the server may close silently or answer 408; either is fine

    def test_idempotency_key(self):
        order = small_order("PO-idem")
        key = {"Idempotency-Key": "order-PO-idem-1"}
        status, hdrs, first = self.server.post_order(order, headers=key)
        self.assertEqual(status, 202, first)
        self.assertNotEqual(hdrs.get("idempotency-replayed"), "true")

        # Same key, byte-identical body: the original job, marked as replayed.
        status, hdrs, again = self.server.post_order(order, headers=key)
        self.assertIn(status, (200, 202), again)
        self.assertEqual(again["id"], first["id"])
        self.assertEqual(hdrs.get("idempotency-replayed"), "true")
        self.server.wait_finished(first["id"])
        status, hdrs, again = self.server.post_order(order, headers=key)
        self.assertEqual(status, 200, again)
        self.assertEqual(again["id"], first["id"])
        self.assertEqual(again["status"], "succeeded")

        # Same key, another body.
        other = small_order("PO-idem-other")
        status, hdrs, data = self.server.request("POST", "/v1/orders", other, key)
        self.assert_problem("key reuse", status, hdrs, data, 422, "idempotency-key-reuse")
        # The same content with other whitespace is another body too (byte-identical rule).
        status, hdrs, data = self.server.request("POST", "/v1/orders", json.dumps(order, indent=2), key)
        self.assert_problem("key reuse, reformatted", status, hdrs, data, 422, "idempotency-key-reuse")

        jobs = self.server.list_all()
        self.assertEqual([j["id"] for j in jobs], [first["id"]], "no second job was created")
        self.assertTrue(self.server.healthy())

    # --- issue 6: strings, duplicate members, plan key order -------------------------------

    def test_oversized_strings_are_refused_quickly_with_a_pointer(self):
        # The order: a 100 KB sku on 1000 units made a 100 MB plan and an 8 s POST.
        cases = [("100 KB sku", with_item(sku="S" * 100 * 1024, quantity=1000), "/items/0/sku"),
                 ("257-byte order_id", dict(small_order(), order_id="P" * 257), "/order_id"),
                 ("1 MB units", dict(small_order(), units="m" * (1 << 20)), "/units"),
                 ("sku with a newline", with_item(sku="A\nB"), "/items/0/sku")]
        for name, order, pointer in cases:
            with self.subTest(name):
                started = time.monotonic()
                status, hdrs, data = self.server.request("POST", "/v1/orders", order)
                elapsed = time.monotonic() - started
                problem = self.assert_problem(name, status, hdrs, data, 422, "validation", pointer)
                self.assertLess(len(data), 4096, "%s: the problem echoes the input" % name)
                self.assertLess(elapsed, 10, "%s: %.1f s to refuse" % (name, elapsed))
                self.assertEqual(len(problem["errors"]), 1, problem)
        # At the limits, accepted.
        order = dict(small_order(), order_id="P" * 256)
        order["items"][0]["sku"] = "S" * 128
        status, _, job = self.server.post_order(order)
        self.assertEqual(status, 202, job)
        self.assertTrue(self.server.healthy())

    def test_duplicate_members_are_refused_with_the_pointer(self):
        text = json.dumps(small_order("PO-dup"))
        text = text.replace('"quantity": 3', '"quantity": 1, "quantity": 5', 1)
        self.assertIn('"quantity": 1, "quantity": 5', text)
        status, hdrs, data = self.server.request("POST", "/v1/orders", text)
        problem = self.assert_problem("duplicate quantity", status, hdrs, data, 422, "validation",
                                      "/items/0/quantity")
        self.assertEqual(len(problem["errors"]), 1, problem)
        # The top level too, and unknown members count.
        text = json.dumps(small_order("PO-dup"))[:-1] + ', "note": 1, "note": 2}'
        status, hdrs, data = self.server.request("POST", "/v1/orders", text)
        self.assert_problem("duplicate note", status, hdrs, data, 422, "validation", "/note")
        self.assertEqual(self.server.list_all(), [], "no job was created")

    def test_plan_keys_come_in_the_readme_order(self):
        status, _, data = self.server.request("POST", "/v1/orders", small_order("PO-keys"),
                                              {"Prefer": "wait=30"})
        self.assertEqual(status, 200, data[:300])
        result = json.loads(data, object_pairs_hook=list)
        result = dict(result)["result"]
        self.assertEqual([k for k, _ in result],
                         ["planner", "order_id", "units", "bins", "unpacked", "stats", "stability"])
        bin_keys = [k for k, _ in dict(result)["bins"][0]]
        self.assertEqual(bin_keys, ["index", "size", "utilization", "weight", "cog", "placements"])
        placement = dict(dict(result)["bins"][0])["placements"][0]
        self.assertEqual([k for k, _ in placement],
                         ["sku", "unit", "position", "size", "sequence", "support",
                          "com_margin", "load"])
        stats = [k for k, _ in dict(result)["stats"]]
        self.assertEqual(stats, ["bins", "units", "placed", "utilization", "volume_lower_bound",
                                 "top_down_buildable", "elapsed_ms"])


if __name__ == "__main__":
    unittest.main()
