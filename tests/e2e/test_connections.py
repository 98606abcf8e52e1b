"""Connection exhaustion: one client address holding or hammering connections must not lock other
clients out. The attacker uses 127.0.0.1, the well-behaved client binds 127.0.0.2 as its source
(both are loopback on Linux), so the server sees two client addresses."""

import http.client
import json
import resource
import select
import socket
import threading
import time
import unittest

import harness
from harness import parse_raw_response, validate

HOST = "127.0.0.1"  # where the server listens
ATTACKER = "127.0.0.1"
CLIENT = "127.0.0.2"
IDLE_CONNECTIONS = 2000
PER_CLIENT = 128  # the default --max-connections-per-client


def setUpModule():
    # The test itself holds thousands of sockets.
    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    wanted = hard if hard != resource.RLIM_INFINITY else 65536
    if soft < wanted:
        resource.setrlimit(resource.RLIMIT_NOFILE, (wanted, hard))


def open_files_limit():
    return resource.getrlimit(resource.RLIMIT_NOFILE)[0]


def read_until_closed(sock, timeout):
    """Everything the server sends until it closes the connection or `timeout` passes."""
    return harness.recv_until(sock, timeout)


def readable(socks, timeout):
    """Indexes of the sockets with something to read (data or a close) within `timeout`."""
    poller = select.poll()  # select.select cannot watch descriptors above 1023
    by_fd = {}
    for i, s in enumerate(socks):
        poller.register(s.fileno(), select.POLLIN)
        by_fd[s.fileno()] = i
    return {by_fd[fd] for fd, _ in poller.poll(int(timeout * 1000))}


def wait_readable(socks, at_least, timeout):
    deadline = time.monotonic() + timeout
    ready = readable(socks, 0)
    while len(ready) < at_least and time.monotonic() < deadline:
        time.sleep(0.05)
        ready = readable(socks, 0)
    return ready


def is_refusal(data):
    """True for the canned 503 problem with Retry-After."""
    if not data.startswith(b"HTTP/1.1 503"):
        return False
    _, headers, body = parse_raw_response(data)
    if headers.get("retry-after") != "1" or not headers.get("content-type", "").startswith(
            "application/problem+json"):
        return False
    problem = json.loads(body)
    validate("Problem", problem)
    return problem["type"] == "urn:jampacker:problem:too-many-connections"


def p99(values):
    ordered = sorted(values)
    return ordered[max(0, -(-len(ordered) * 99 // 100) - 1)]


class Attacker:
    """A thread that connects from ATTACKER again and again, reading whatever the server says."""

    def __init__(self, port, duration=30, max_attempts=20000):
        self.port = port
        self.deadline = time.monotonic() + duration
        self.max_attempts = max_attempts
        self.stop = threading.Event()
        self.answers = []  # raw bytes the server sent on each connection
        self.errors = 0
        self.thread = threading.Thread(target=self._run, daemon=True)

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.stop.set()
        self.thread.join(10)

    def _run(self):
        while (not self.stop.is_set() and time.monotonic() < self.deadline
               and len(self.answers) + self.errors < self.max_attempts):
            try:
                sock = socket.create_connection((HOST, self.port), timeout=2,
                                                source_address=(ATTACKER, 0))
            except OSError:
                self.errors += 1
                time.sleep(0.01)
                continue
            try:
                self.answers.append(read_until_closed(sock, 2))
            finally:
                sock.close()


class ConnectionExhaustionTest(harness.ServerTestCase):

    def open_idle(self, port, count, source):
        socks = []
        for _ in range(count):
            socks.append(socket.create_connection((HOST, port), timeout=10,
                                                  source_address=(source, 0)))
        return socks

    def close_all(self, socks):
        for s in socks:
            s.close()

    def timed_healthz(self, port, n, keep_alive=False):
        """n GET /healthz from CLIENT, each on a new connection unless `keep_alive`; returns
        (latencies, failures)."""
        latencies, failures = [], []
        conn = None
        for _ in range(n):
            started = time.monotonic()
            if conn is None:
                conn = http.client.HTTPConnection(HOST, port, timeout=5,
                                                  source_address=(CLIENT, 0))
            try:
                conn.request("GET", "/healthz")
                resp = conn.getresponse()
                body = resp.read()
                if resp.status != 200 or json.loads(body) != {"status": "ok"}:
                    failures.append((resp.status, body[:200]))
            except (OSError, http.client.HTTPException) as e:
                failures.append(repr(e))
            finally:
                if not keep_alive:
                    conn.close()
                    conn = None
            latencies.append(time.monotonic() - started)
        if conn is not None:
            conn.close()
        return latencies, failures

    def test_one_address_cannot_lock_out_others(self):
        count = min(IDLE_CONNECTIONS, open_files_limit() - 300)
        self.assertGreaterEqual(count, 1000, "RLIMIT_NOFILE too low for this test")
        # Defaults: --max-connections 1024, --max-connections-per-client 128; a long header
        # timeout so that idle connections are not simply timed out during the test.
        server = self.start_server(extra=["--header-timeout-ms", "60000"])
        idle = self.open_idle(server.port, count, ATTACKER)
        try:
            with Attacker(server.port) as attacker:
                # The attacker is hammering before the measured client starts.
                deadline = time.monotonic() + 10
                while len(attacker.answers) < 20 and time.monotonic() < deadline:
                    time.sleep(0.01)
                latencies, failures = self.timed_healthz(server.port, 200)
            self.assertEqual(failures, [], "the other client was not served")
            self.assertLess(p99(latencies), 0.1, "p99 latency %.3f s" % p99(latencies))
            self.assertGreaterEqual(len(attacker.answers), 20, "the attacker never connected")
            refused = sum(1 for a in attacker.answers if is_refusal(a))
            self.assertEqual(refused, len(attacker.answers),
                             "attacker connections over the limit must get 503 + Retry-After: %r"
                             % [a[:120] for a in attacker.answers if not is_refusal(a)][:3])

            # Of the idle connections, at most 128 are held; the rest were refused with a 503.
            ready = wait_readable(idle, count - PER_CLIENT, 10)
            self.assertLessEqual(count - len(ready), PER_CLIENT,
                                 "more than --max-connections-per-client were held")
            for i in ready:
                data = read_until_closed(idle[i], 2)
                self.assertTrue(is_refusal(data), "idle connection %d: %r" % (i, data[:200]))
        finally:
            self.close_all(idle)
        self.assertTrue(server.healthy())

    def test_idle_connections_are_shed_near_the_limit(self):
        # One address may fill the server here; above 3/4 of --max-connections, connections
        # without a complete request go after 1 s instead of the 60 s header timeout, and the
        # reserve admits a newcomer even while the server is full.
        server = self.start_server(extra=["--max-connections", "200",
                                          "--max-connections-per-client", "100000",
                                          "--header-timeout-ms", "60000"])
        idle = self.open_idle(server.port, 200, ATTACKER)
        try:
            # A client with no connection gets in, whether or not shedding has begun.
            latencies, failures = self.timed_healthz(server.port, 5, keep_alive=True)
            self.assertEqual(failures, [])

            # Idle connections are shed, well before the header timeout, until no more than
            # 3/4 (150) are open; then shedding stops.
            ready = wait_readable(idle, 50, 15)
            self.assertGreaterEqual(len(ready), 50, "idle connections were not shed")
            # Watch for a while (more than two 1 s shedding rounds) that no more go: this
            # checks that something does not happen, so it has to be a fixed window.
            time.sleep(2.5)
            ready = readable(idle, 0)
            # 200 -> 150; a few more only if the measured client held a connection meanwhile.
            self.assertLessEqual(len(ready), 56, "shedding must stop at 3/4 of the limit")
            for i in ready:
                self.assertEqual(read_until_closed(idle[i], 2), b"", "shed without an answer")
        finally:
            self.close_all(idle)
        self.assertTrue(server.healthy())

    def test_out_of_descriptors_does_not_wedge_the_listener(self):
        # The server may open only 64 files: connections past what fits are answered 503
        # instead of waiting in the backlog, and once descriptors are free again the server
        # serves as before.
        server = self.start_server("fds.db", extra=["--max-connections-per-client", "100000"],
                                   fd_limit=64)
        self.assertTrue(any('"fd_limit":64' in line for line in server.log), server.log_tail())
        idle = self.open_idle(server.port, 120, ATTACKER)
        try:
            # At most 64 fit; every other connection is answered at once.
            ready = wait_readable(idle, 120 - 64, 10)
            self.assertGreaterEqual(len(ready), 120 - 64, "connections past the descriptors hang")
            for i in ready:
                data = read_until_closed(idle[i], 2)
                self.assertTrue(is_refusal(data), "connection %d: %r" % (i, data[:200]))
        finally:
            self.close_all(idle)
        deadline = time.monotonic() + 10
        while not server.healthy() and time.monotonic() < deadline:
            time.sleep(0.05)
        self.assertTrue(server.healthy(), "the listener is stuck")


if __name__ == "__main__":
    unittest.main()
