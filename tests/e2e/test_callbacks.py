"""Callbacks against a real local receiver (Python http.server): the signed job document, a
retry after a 500, every attempt in the job's event log, a delivery pending at a kill -9 resumed
after the restart, and the SSRF guard (loopback refused at POST without
--allow-private-callbacks). The receiver is on loopback, so the delivering servers allow it."""

import hashlib
import hmac
import http.server
import json
import os
import ssl
import subprocess
import threading
import time
import unittest

import harness
from harness import small_order
from test_flows import read_sse

PROBLEM = "urn:jampacker:problem:"


class Receiver:
    """An HTTP receiver on 127.0.0.1 answering each POST with the next of `statuses` (the last
    one repeats); it records (headers, body, time received)."""

    def __init__(self, statuses, tls_context=None):
        self.statuses = list(statuses)
        self.received = []
        self.cond = threading.Condition()
        receiver = self

        class Handler(http.server.BaseHTTPRequestHandler):
            def do_POST(self):
                body = self.rfile.read(int(self.headers.get("Content-Length", "0")))
                with receiver.cond:
                    receiver.received.append((dict(self.headers), body, time.time()))
                    n = len(receiver.received)
                    status = receiver.statuses[min(n, len(receiver.statuses)) - 1]
                    receiver.cond.notify_all()
                self.send_response(status)
                self.send_header("Content-Length", "0")
                self.end_headers()

            def log_message(self, *args):
                pass

        self.httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.port = self.httpd.server_address[1]
        self.scheme = "http"
        if tls_context:
            self.httpd.socket = tls_context.wrap_socket(self.httpd.socket, server_side=True)
            self.scheme = "https"
        threading.Thread(target=self.httpd.serve_forever, daemon=True).start()

    def url(self, path="/hooks/jampacker?source=e2e"):
        return "%s://127.0.0.1:%d%s" % (self.scheme, self.port, path)

    def wait_for(self, count, timeout=30):
        deadline = time.monotonic() + timeout
        with self.cond:
            while len(self.received) < count:
                left = deadline - time.monotonic()
                if left <= 0:
                    raise AssertionError("receiver got %d of %d callbacks within %ss"
                                         % (len(self.received), count, timeout))
                self.cond.wait(left)
            return list(self.received)

    def close(self):
        self.httpd.shutdown()
        self.httpd.server_close()


def verify_signature(secret, header, body, tolerance_s=300):
    """The README's receiver-side check: returns True when `header` signs `body` recently."""
    fields = dict(part.split("=", 1) for part in header.split(","))
    expected = hmac.new(secret.encode(), fields["t"].encode() + b"." + body,
                        hashlib.sha256).hexdigest()
    fresh = abs(time.time() - int(fields["t"])) <= tolerance_s
    return fresh and hmac.compare_digest(expected, fields["v1"])


def callback_events(server, job_id, count, timeout=30):
    """The job's "callback" events once there are `count` (each attempt is recorded right after
    the receiver answers, so wait for it)."""
    deadline = time.monotonic() + timeout
    while True:
        events = [e for e in read_sse(server, "/v1/jobs/%s/events" % job_id, {"Last-Event-ID": "0"})
                  if e["event"] == "callback"]
        if len(events) >= count:
            return events
        if time.monotonic() > deadline:
            raise AssertionError("only %d callback events after %ss: %s" % (len(events), timeout, events))
        time.sleep(0.05)


class CallbackTest(harness.ServerTestCase):

    def setUp(self):
        super().setUp()
        self.receiver = None

    def tearDown(self):
        if self.receiver:
            self.receiver.close()
        super().tearDown()

    def delivering_server(self, initial_ms=200, **kwargs):
        return self.start_server(extra=["--allow-private-callbacks",
                                        "--callback-retry-initial-ms", str(initial_ms),
                                        "--callback-timeout-ms", "5000"], **kwargs)

    def test_signed_document_retried_after_a_500_and_logged(self):
        self.receiver = Receiver([500, 200])
        server = self.delivering_server()
        # Generated at the first start, beside the database.
        with open(server.db_path + ".callback-secret") as f:
            secret = f.read().strip()
        self.assertEqual(len(secret), 64)
        self.assertEqual(os.stat(server.db_path + ".callback-secret").st_mode & 0o777, 0o600)

        order = dict(small_order("PO-callback"), callback_url=self.receiver.url())
        status, _, job = server.post_order(order)
        self.assertEqual(status, 202, job)
        finished = server.wait_finished(job["id"])
        self.assertEqual(finished["status"], "succeeded")

        received = self.receiver.wait_for(2)
        _, document_bytes = server.request("GET", "/v1/jobs/" + job["id"])[1:]
        for headers, body, _ in received:
            self.assertEqual(headers["Content-Type"], "application/json")
            self.assertTrue(verify_signature(secret, headers["Jampacker-Signature"], body), headers)
            self.assertFalse(verify_signature("x" * 64, headers["Jampacker-Signature"], body))
            self.assertFalse(verify_signature(secret, headers["Jampacker-Signature"], body + b" "))
            # The very document GET /v1/jobs/{id} serves, plan included.
            self.assertEqual(body, document_bytes)
        self.assertEqual(json.loads(received[1][1])["id"], job["id"])
        self.assertIn("result", json.loads(received[1][1]))

        events = callback_events(server, job["id"], 2)
        first, second = events[0]["data"], events[1]["data"]
        self.assertEqual((first["attempt"], first["status"], first["delivered"]), (1, 500, False))
        self.assertIsNotNone(first["next_retry_at"])
        self.assertEqual((second["attempt"], second["status"], second["delivered"]), (2, 200, True))
        self.assertIsNone(second["next_retry_at"])
        # Backoff: the retry came no sooner than half the initial delay (200 ms) after the first.
        self.assertGreaterEqual(received[1][2] - received[0][2], 0.09)
        # Delivered: no third attempt, and the job document did not change (same ETag).
        status, headers, after = server.get_job(job["id"])
        self.assertEqual(after, json.loads(document_bytes))
        self.assertEqual(len(callback_events(server, job["id"], 2)), 2)
        # A fresh reader of the finished job starts at the event that finished it.
        fresh = read_sse(server, "/v1/jobs/%s/events" % job["id"])
        self.assertEqual([e["event"] for e in fresh], ["status", "callback", "callback"])
        self.assertEqual(fresh[0]["data"]["status"], "succeeded")

    def test_a_delivery_pending_at_a_crash_resumes_after_the_restart(self):
        self.receiver = Receiver([500, 200])
        secret_path = os.path.join(self.tmp, "callback.secret")
        with open(secret_path, "w") as f:
            f.write("e2e-secret-" + "0123456789abcdef" * 3 + "\n")
        # 2.5 to 5 s between the first attempt and the retry: time to kill the server between.
        server = self.start_server(extra=["--allow-private-callbacks", "--callback-secret-file",
                                          secret_path, "--callback-retry-initial-ms", "5000"])
        status, _, job = server.post_order(dict(small_order("PO-crash"), callback_url=self.receiver.url()))
        self.assertEqual(status, 202, job)
        server.wait_finished(job["id"])
        callback_events(server, job["id"], 1)
        server.kill()
        self.assertEqual(len(self.receiver.received), 1)

        restarted = self.start_server(extra=["--allow-private-callbacks", "--callback-secret-file",
                                             secret_path, "--callback-retry-initial-ms", "5000"])
        received = self.receiver.wait_for(2, timeout=30)
        with open(secret_path) as f:
            secret = f.read().strip()
        self.assertTrue(verify_signature(secret, received[1][0]["Jampacker-Signature"], received[1][1]))
        events = callback_events(restarted, job["id"], 2)
        self.assertEqual([e["data"]["attempt"] for e in events], [1, 2])
        self.assertTrue(events[1]["data"]["delivered"])

    def test_https_certificates_are_verified(self):
        # A self-signed certificate for 127.0.0.1: valid for the address, trusted by no CA.
        cert, key = os.path.join(self.tmp, "cert.pem"), os.path.join(self.tmp, "key.pem")
        subprocess.run(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", key,
                        "-out", cert, "-days", "1", "-subj", "/CN=127.0.0.1",
                        "-addext", "subjectAltName=IP:127.0.0.1"], check=True, capture_output=True)
        context = ssl.SSLContext(ssl.PROTOCOL_TLS_SERVER)
        context.load_cert_chain(cert, key)
        self.receiver = Receiver([200], tls_context=context)
        server = self.start_server(extra=["--allow-private-callbacks", "--callback-retry-window-ms", "0"])
        status, _, job = server.post_order(dict(small_order("PO-tls"), callback_url=self.receiver.url()))
        self.assertEqual(status, 202, job)
        server.wait_finished(job["id"])
        attempt = callback_events(server, job["id"], 1)[0]["data"]
        self.assertIsNone(attempt["status"], attempt)
        self.assertIn("certificate verify failed", attempt["error"])
        self.assertIsNone(attempt["next_retry_at"], "a window of 0: one attempt")
        self.assertEqual(self.receiver.received, [], "no request reached an unverified receiver")

    def test_private_targets_are_refused_at_post_without_the_flag(self):
        server = self.start_server()
        for url in ["http://127.0.0.1:9/hook", "http://localhost/hook", "http://[::1]/",
                    "http://[::ffff:127.0.0.1]/", "http://10.0.0.8/", "http://169.254.169.254/latest",
                    "http://[fe80::1]/", "http://0.0.0.0/", "http://2130706433/"]:
            with self.subTest(url):
                status, headers, problem = server.post_order(dict(small_order("PO-ssrf"), callback_url=url))
                self.assertEqual(status, 422, problem)
                self.assertTrue(headers["content-type"].startswith("application/problem+json"))
                harness.validate("Problem", problem)
                self.assertEqual(problem["type"], PROBLEM + "validation")
                errors = {e["pointer"]: e["message"] for e in problem["errors"]}
                self.assertIn("/callback_url", errors)
                self.assertIn("--allow-private-callbacks", errors["/callback_url"])
        for url in ["ftp://example.com/", "http://user@example.com/", "http://example.com/#x",
                    "http://example.com/" + "a" * 2100, "http://no-such-host.invalid/"]:
            with self.subTest(url):
                status, _, problem = server.post_order(dict(small_order("PO-bad-url"), callback_url=url))
                self.assertEqual(status, 422, problem)
                self.assertIn("/callback_url", [e["pointer"] for e in problem["errors"]])
        self.assertEqual(server.list_all(), [], "no refused order became a job")


if __name__ == "__main__":
    unittest.main()
