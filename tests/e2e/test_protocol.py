"""HTTP conformance (RFC 9110/9112) and bounded echoes, against the real server: HEAD, 501, Host,
absolute-form targets, percent-decoded paths, strict list queries, the Prefer: wait cap, 408 for
requests that do not arrive, and problem details that do not echo 10 kB of client input."""

import http.client
import json
import socket
import time
import unittest

import harness
from harness import parse_raw_response, raw_exchange, small_order, validate

PROBLEM = "urn:jampacker:problem:"


class ProtocolTest(harness.ServerTestCase):

    def setUp(self):
        super().setUp()
        # Short timeouts keep the 408 cases fast.
        self.server = self.start_server(extra=["--header-timeout-ms", "1000",
                                               "--read-timeout-ms", "1000"])

    def assert_problem(self, status, headers, body, want_status, slug, pointer=None):
        self.assertEqual(status, want_status, body[:300])
        self.assertTrue(headers.get("content-type", "").startswith("application/problem+json"),
                        headers)
        problem = json.loads(body)
        validate("Problem", problem)
        self.assertEqual(problem["type"], PROBLEM + slug)
        self.assertEqual(problem["status"], want_status)
        self.assertTrue(headers.get("x-request-id"))
        if pointer is not None:
            self.assertIn(pointer, [e["pointer"] for e in problem.get("errors", [])], problem)
        return problem

    def raw(self, payload, read_timeout=10):
        data = raw_exchange(self.server.port, payload, read_timeout=read_timeout)
        self.assertTrue(data, "no answer to %r" % payload[:80])
        return parse_raw_response(data)

    def new_job(self):
        status, _, job = self.server.post_order(small_order("PO-protocol"))
        self.assertEqual(status, 202, job)
        return job["id"]

    # --- HEAD -------------------------------------------------------------------------------

    def test_head_wherever_get_works(self):
        job_id = self.new_job()
        self.server.wait_finished(job_id)
        conn = http.client.HTTPConnection("127.0.0.1", self.server.port, timeout=30)
        try:
            for path in ["/healthz", "/readyz", "/metrics", "/openapi.yaml", "/v1/jobs",
                         "/v1/jobs/" + job_id, "/v1/jobs?limit=1"]:
                with self.subTest(path=path):
                    conn.request("GET", path)
                    get = conn.getresponse()
                    get_body = get.read()
                    conn.request("HEAD", path)
                    head = conn.getresponse()
                    head_body = head.read()  # http.client reads no body for HEAD
                    self.assertEqual(head.status, get.status)
                    self.assertEqual(head_body, b"")
                    self.assertEqual(head.getheader("Content-Type"), get.getheader("Content-Type"))
                    if path != "/metrics":  # metrics change between the two requests
                        self.assertEqual(int(head.getheader("Content-Length")), len(get_body))
                    if path.startswith("/v1/jobs/"):
                        self.assertEqual(head.getheader("ETag"), get.getheader("ETag"))
            # No stray body bytes were sent: the same connection still parses a GET.
            conn.request("GET", "/healthz")
            after = conn.getresponse()
            self.assertEqual(json.loads(after.read()), {"status": "ok"})
        finally:
            conn.close()
        status, hdrs, _ = self.server.request("HEAD", "/v1/jobs/j000000000000000000000000")
        self.assertEqual(status, 404)
        self.assertTrue(hdrs.get("content-type", "").startswith("application/problem+json"))
        status, hdrs, _ = self.server.request("HEAD", "/v1/orders")
        self.assertEqual(status, 405)
        self.assertEqual(hdrs.get("allow"), "POST")
        status, hdrs, _ = self.server.request("PUT", "/healthz")
        self.assertEqual(status, 405)
        self.assertEqual(hdrs.get("allow"), "GET, HEAD")

    # --- methods, Host, request targets -------------------------------------------------------

    def test_unknown_methods_are_501_known_ones_405(self):
        for method in ["BREW", "PROPFIND", "get", "X" * 10000]:
            with self.subTest(method=method[:20]):
                status, hdrs, body = self.raw(("%s /healthz HTTP/1.1\r\nHost: x\r\n"
                                               "Connection: close\r\n\r\n" % method).encode())
                problem = self.assert_problem(status, hdrs, body, 501, "not-implemented")
                self.assertLess(len(problem["detail"]), 300)
        for method in ["PUT", "PATCH", "OPTIONS"]:
            with self.subTest(method=method):
                status, hdrs, body = self.server.request(method, "/healthz")
                self.assert_problem(status, hdrs, body, 405, "method-not-allowed")
        self.assertTrue(self.server.healthy())

    def test_http11_without_host_is_400(self):
        status, hdrs, body = self.raw(b"GET /healthz HTTP/1.1\r\n\r\n")
        self.assert_problem(status, hdrs, body, 400, "bad-request", "/headers/Host")
        status, hdrs, body = self.raw(b"GET /healthz HTTP/1.1\r\nHost: a\r\nHost: b\r\n\r\n")
        self.assert_problem(status, hdrs, body, 400, "bad-request")
        status, _, body = self.raw(b"GET /healthz HTTP/1.0\r\n\r\n")  # 1.0 needs none
        self.assertEqual(status, 200, body)
        self.assertTrue(self.server.healthy())

    def test_absolute_form_targets(self):
        port = self.server.port
        status, _, body = self.raw(("GET http://127.0.0.1:%d/healthz HTTP/1.1\r\n"
                                    "Host: 127.0.0.1\r\nConnection: close\r\n\r\n"
                                    % port).encode())
        self.assertEqual(status, 200, body)
        self.assertEqual(json.loads(body), {"status": "ok"})
        status, _, body = self.raw(("GET http://127.0.0.1:%d/v1/jobs?limit=1 HTTP/1.1\r\n"
                                    "Host: 127.0.0.1\r\nConnection: close\r\n\r\n" % port).encode())
        self.assertEqual(status, 200, body)
        self.assertIn("jobs", json.loads(body))

    def test_percent_encoded_path_segments(self):
        job_id = self.new_job()
        # "%6A" is "j": the same job.
        status, _, job = self.server.json_request("GET", "/v1/jobs/%6A" + job_id[1:])
        self.assertEqual(status, 200, job)
        self.assertEqual(job["id"], job_id)
        encoded = "".join("%%%02X" % ord(c) for c in job_id)
        status, _, job = self.server.json_request("GET", "/v1/jobs/" + encoded)
        self.assertEqual(status, 200, job)
        self.assertEqual(job["id"], job_id)
        status, _, _ = self.server.json_request("GET", "/v1/%6Aobs/" + job_id)
        self.assertEqual(status, 200)
        # A decoded '/' does not make a new segment: ".../<id>%2Fcancel" is the job route.
        status, hdrs, body = self.server.request("POST", "/v1/jobs/%s%%2Fcancel" % job_id)
        self.assert_problem(status, hdrs, body, 405, "method-not-allowed")
        status, hdrs, body = self.server.request("GET", "/v1/jobs/%s%%2Fcancel" % job_id)
        self.assert_problem(status, hdrs, body, 404, "not-found")
        # Invalid escapes are a bad request.
        for path in ["/v1/jobs/%zz", "/v1/jobs/j%4", "/heal%thz"]:
            with self.subTest(path=path):
                status, hdrs, body = self.server.request("GET", path)
                self.assert_problem(status, hdrs, body, 400, "bad-request", "/path")

    # --- list queries -------------------------------------------------------------------------

    def test_list_query_parameters_are_strict(self):
        cases = [
            ("page_token=", "/query/page_token"),
            ("limit=5&page_token=", "/query/page_token"),
            ("limit=1&limit=2", "/query/limit"),
            ("limit=2&limit=2", "/query/limit"),
            ("status=queued&status=running", "/query/status"),
            ("status=", "/query/status"),
            ("limit=", "/query/limit"),
        ]
        for query, pointer in cases:
            with self.subTest(query=query):
                status, hdrs, body = self.server.request("GET", "/v1/jobs?" + query)
                problem = self.assert_problem(status, hdrs, body, 400, "bad-request", pointer)
                self.assertTrue(problem.get("detail"))
        status, _, page = self.server.json_request("GET", "/v1/jobs?limit=1&unknown=1&unknown=2")
        self.assertEqual(status, 200, page)

    # --- Prefer: wait -------------------------------------------------------------------------

    def test_huge_prefer_wait_means_the_maximum(self):
        started = time.monotonic()
        status, hdrs, job = self.server.post_order(
            small_order("PO-wait"), headers={"Prefer": "wait=99999999999999999999"})
        self.assertEqual(status, 200, job)  # held until finished, not ignored (202)
        self.assertEqual(job["status"], "succeeded")
        self.assertEqual(hdrs.get("preference-applied"), "wait=60")
        self.assertLess(time.monotonic() - started, 60)

    # --- timeouts -----------------------------------------------------------------------------

    def test_short_body_gets_408_after_the_read_timeout(self):
        head = (b"POST /v1/orders HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                b"Content-Length: 1000\r\n\r\n{\"bin\":")
        started = time.monotonic()
        status, hdrs, body = self.raw(head, read_timeout=15)
        elapsed = time.monotonic() - started
        problem = self.assert_problem(status, hdrs, body, 408, "request-timeout")
        self.assertIn("--read-timeout-ms", problem["detail"])
        self.assertGreaterEqual(elapsed, 0.9, "408 before --read-timeout-ms (1000 ms)")
        self.assertLess(elapsed, 10)
        self.assertEqual(hdrs.get("connection"), "close")
        self.assertTrue(self.server.healthy())

    def test_partial_header_gets_408_idle_connection_is_closed(self):
        status, hdrs, body = self.raw(b"GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\n",
                                      read_timeout=15)
        self.assert_problem(status, hdrs, body, 408, "request-timeout")
        # Nothing sent at all: closed without an answer, after the header timeout.
        sock = socket.create_connection(("127.0.0.1", self.server.port), timeout=15)
        try:
            started = time.monotonic()
            self.assertEqual(sock.recv(100), b"")
            self.assertLess(time.monotonic() - started, 10)
        finally:
            sock.close()

    # --- echoed input -------------------------------------------------------------------------

    def test_echoed_input_is_truncated(self):
        long_id = "j" + "x" * 10000
        for method, path in [("GET", "/v1/jobs/" + long_id), ("DELETE", "/v1/jobs/" + long_id),
                             ("POST", "/v1/jobs/%s/cancel" % long_id),
                             ("GET", "/v1/jobs/%s/events" % long_id)]:
            with self.subTest(method=method, path=path[-10:]):
                status, hdrs, body = self.server.request(method, path)
                problem = self.assert_problem(status, hdrs, body, 404, "not-found")
                self.assertLess(len(problem["detail"]), 200, problem["detail"][:300])
                self.assertIn("jxxxx", problem["detail"])
                self.assertIn("\u2026", problem["detail"])
                self.assertLess(len(body), 1000)


if __name__ == "__main__":
    unittest.main()
