"""End-to-end harness: runs the real `jampacker serve` and talks HTTP to it.

Environment (set by tests/e2e/CMakeLists.txt): JAMPACKER_BIN (the binary), JAMPACKER_SOURCE_DIR
(the repository, for openapi.yaml). Standard library + jsonschema + yaml only, so Debian's
/usr/bin/python3 with python3-jsonschema and python3-yaml runs it.
"""

import http.client
import json
import os
import random
import shutil
import signal
import socket
import subprocess
import tempfile
import threading
import time
import unittest

import jsonschema
import yaml

BINARY = os.environ.get("JAMPACKER_BIN", "")
SOURCE_DIR = os.environ.get("JAMPACKER_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
OPENAPI_PATH = os.path.join(SOURCE_DIR, "openapi.yaml")
FINISHED = ("succeeded", "failed", "canceled")


def brief(job):
    """A job without its (possibly huge) plan, for assertion messages."""
    if isinstance(job, dict) and "result" in job:
        job = dict(job, result="<plan of %d bins>" % len(job["result"].get("bins", [])))
    return job


class Server:
    """One `jampacker serve` process on an ephemeral port, its stderr log kept in memory."""

    def __init__(self, db_path, workers=2, store="sqlite", extra=(), fd_limit=None):
        self.db_path = db_path
        self.args = [BINARY, "serve", "--host", "127.0.0.1", "--port", "0", "--db", db_path,
                     "--store", store, "--workers", str(workers), *extra]
        if fd_limit is not None:
            self.args = fd_limited(fd_limit, self.args)
        self.proc = None
        self.port = None
        self.log = []
        self._listening = threading.Event()

    def start(self, timeout=20, wait_ready=True):
        """Starts the server and waits (up to `timeout` s in all) until it listens and, unless
        `wait_ready` is false, until GET /readyz answers 200: tests never assume readiness."""
        deadline = time.monotonic() + timeout
        self.proc = subprocess.Popen(self.args, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.PIPE)
        threading.Thread(target=self._read_log, daemon=True).start()
        if not self._listening.wait(timeout):
            self.kill()
            raise AssertionError("server did not log 'listening' within %ss; log:\n%s"
                                 % (timeout, self.log_tail()))
        if wait_ready:
            self.wait_ready(max(1.0, deadline - time.monotonic()))
        return self

    def wait_ready(self, timeout=20, interval=0.05):
        """Polls GET /readyz until it answers 200; returns its document."""
        deadline = time.monotonic() + timeout
        last = None
        while True:
            try:
                status, _, doc = self.json_request("GET", "/readyz", timeout=max(1.0, timeout))
                if status == 200:
                    return doc
                last = (status, doc)
            except (OSError, http.client.HTTPException, ValueError) as e:
                last = e
            if time.monotonic() > deadline:
                raise AssertionError("server not ready within %ss (last answer %r); log:\n%s"
                                     % (timeout, last, self.log_tail()))
            time.sleep(interval)

    def _read_log(self):
        for raw in self.proc.stderr:
            line = raw.decode("utf-8", "replace").rstrip("\n")
            self.log.append(line)
            if self.port is None:
                try:
                    entry = json.loads(line)
                except ValueError:
                    continue
                if isinstance(entry, dict) and entry.get("msg") == "listening":
                    self.port = int(entry["port"])
                    self._listening.set()
        self.proc.stderr.close()

    def log_tail(self, n=30):
        return "\n".join(self.log[-n:])

    def alive(self):
        return self.proc is not None and self.proc.poll() is None

    def terminate(self, timeout=30):
        """SIGTERM; returns the exit code."""
        self.proc.send_signal(signal.SIGTERM)
        try:
            return self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self.kill()
            raise AssertionError("server did not exit within %ss of SIGTERM" % timeout)

    def kill(self):
        if self.proc is not None and self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait(10)

    # --- HTTP -------------------------------------------------------------------------------

    def request(self, method, path, body=None, headers=None, timeout=30):
        """Returns (status, headers as a lower-cased dict, body bytes)."""
        conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)
        try:
            if isinstance(body, (dict, list)):
                body = json.dumps(body).encode()
            elif isinstance(body, str):
                body = body.encode()
            hdrs = dict(headers or {})
            if body is not None and not any(k.lower() == "content-type" for k in hdrs):
                hdrs["Content-Type"] = "application/json"
            conn.request(method, path, body=body, headers=hdrs)
            resp = conn.getresponse()
            data = resp.read()
            return resp.status, {k.lower(): v for k, v in resp.getheaders()}, data
        finally:
            conn.close()

    def json_request(self, method, path, body=None, headers=None, timeout=30):
        status, hdrs, data = self.request(method, path, body, headers, timeout)
        doc = json.loads(data) if data else None
        return status, hdrs, doc

    def post_order(self, order, headers=None):
        return self.json_request("POST", "/v1/orders", order, headers)

    def get_job(self, job_id):
        return self.json_request("GET", "/v1/jobs/" + job_id)

    def wait_finished(self, job_id, timeout=60, interval=0.05):
        deadline = time.monotonic() + timeout
        while True:
            status, _, job = self.get_job(job_id)
            if status == 200 and job["status"] in FINISHED:
                return job
            if time.monotonic() > deadline:
                raise AssertionError("job %s not finished after %ss: %s %s" % (job_id, timeout, status, brief(job)))
            time.sleep(interval)

    def wait_status(self, job_id, wanted, timeout=30, interval=0.02):
        deadline = time.monotonic() + timeout
        while True:
            status, _, job = self.get_job(job_id)
            if status == 200 and job["status"] == wanted:
                return job
            if time.monotonic() > deadline:
                raise AssertionError("job %s never %s within %ss: %s" % (job_id, wanted, timeout, brief(job)))
            time.sleep(interval)

    def list_all(self, status=None, limit=100):
        """Every job, following next_page_token; returns the list of job objects."""
        jobs, token = [], None
        while True:
            query = "limit=%d" % limit
            if status:
                query += "&status=" + status
            if token:
                query += "&page_token=" + token
            code, _, page = self.json_request("GET", "/v1/jobs?" + query)
            assert code == 200, (code, page)
            jobs.extend(page["jobs"])
            token = page["next_page_token"]
            if token is None:
                return jobs

    def healthy(self):
        try:
            status, _, doc = self.json_request("GET", "/healthz", timeout=5)
        except (OSError, http.client.HTTPException):
            return False
        return status == 200 and doc == {"status": "ok"}


def fd_limited(fd_limit, args):
    """`args` run with at most `fd_limit` open files: a shell sets the hard limit, which the
    program cannot raise."""
    return ["/bin/sh", "-c", 'ulimit -n %d && exec "$0" "$@"' % fd_limit] + list(args)


class ServerTestCase(unittest.TestCase):
    """Gives each test class a temp dir; `self.start_server(...)` servers are stopped afterwards."""

    def setUp(self):
        if not BINARY or not os.access(BINARY, os.X_OK):
            self.fail("JAMPACKER_BIN is not an executable: %r" % BINARY)
        self.tmp = tempfile.mkdtemp(prefix="jampacker-e2e-")
        self.servers = []

    def tearDown(self):
        for s in self.servers:
            s.kill()
        if self._failed():
            for s in self.servers:
                print("--- server log (last lines) ---\n" + s.log_tail())
        shutil.rmtree(self.tmp, ignore_errors=True)

    def _failed(self):
        # Python >= 3.11 records a test's failures on the result as they happen.
        result = getattr(getattr(self, "_outcome", None), "result", None)
        if result is None:
            return True
        return any(test is self for test, _ in list(result.errors) + list(result.failures))

    def start_server(self, db_name="jobs.db", **kwargs):
        server = Server(os.path.join(self.tmp, db_name), **kwargs)
        self.servers.append(server)
        return server.start()

    def check_plan(self, order, plan):
        """`jampacker check ORDER PLAN` must accept the plan (exit 0)."""
        order_path = os.path.join(self.tmp, "order-%d.json" % random.getrandbits(40))
        plan_path = order_path.replace("order-", "plan-")
        with open(order_path, "w") as f:
            json.dump(order, f)
        with open(plan_path, "w") as f:
            json.dump(plan, f)
        run = subprocess.run([BINARY, "check", order_path, plan_path], capture_output=True, timeout=60)
        self.assertEqual(run.returncode, 0, "jampacker check rejected the plan:\n%s\n%s"
                         % (run.stdout.decode(errors="replace"), run.stderr.decode(errors="replace")))
        os.remove(order_path)
        os.remove(plan_path)


# --- OpenAPI schemas ------------------------------------------------------------------------

_spec = None


def openapi_spec():
    global _spec
    if _spec is None:
        with open(OPENAPI_PATH) as f:
            _spec = yaml.safe_load(f)
    return _spec


def schema_validator(name):
    """A JSON Schema 2020-12 validator for components/schemas/<name>, resolving $ref in the spec."""
    spec = openapi_spec()
    resolver = jsonschema.RefResolver(base_uri="openapi.yaml", referrer=spec)
    return jsonschema.Draft202012Validator({"$ref": "#/components/schemas/" + name}, resolver=resolver)


_validators = {}


def validate(name, document):
    """Raises AssertionError naming the first schema violation."""
    if name not in _validators:
        _validators[name] = schema_validator(name)
    error = jsonschema.exceptions.best_match(_validators[name].iter_errors(document))
    if error is not None:
        raise AssertionError("%s does not match schema %s: %s at %s"
                             % (json.dumps(document)[:500], name, error.message, list(error.absolute_path)))


# --- orders ---------------------------------------------------------------------------------

def small_order(order_id="PO-1", quantity=3, planner="jampack"):
    return {"order_id": order_id, "units": "mm", "planner": planner,
            "bin": {"size": [1200, 800, 1000], "max_weight": 500},
            "items": [{"sku": "A", "size": [400, 300, 200], "quantity": quantity, "weight": 4.5,
                       "rotation": "any"},
                      {"sku": "B", "size": [250, 250, 250], "quantity": 2, "rotation": "upright"}],
            "options": {"min_support": 0.75, "keep_order": False}}


def random_order(order_id, units, seed, lines=20):
    """`units` cartons of `lines` random SKUs on a pallet: a packing that takes real time."""
    rng = random.Random(seed)
    per_line = max(1, units // lines)
    items = []
    for i in range(lines):
        items.append({"sku": "S%03d" % i,
                      "size": [rng.randint(8, 40) * 10, rng.randint(8, 40) * 10, rng.randint(5, 30) * 10],
                      "quantity": per_line, "weight": rng.randint(1, 20)})
    return {"order_id": order_id, "bin": {"size": [1200, 1000, 1800]}, "items": items}


def big_order(order_id, units=None, seconds=4):
    """An order that keeps one worker busy for at least `seconds` of wall time, however fast the
    machine: options.time_budget_ms makes Jampack's improvement search run exactly that long
    after its first plan (a random order never reaches its volume bound, where the search would
    stop early), on top of the pass itself (size from E2E_BIG_UNITS, for tuning)."""
    units = units or int(os.environ.get("E2E_BIG_UNITS", "60000"))
    order = random_order(order_id, units, seed=units, lines=50)
    order["options"] = {"time_budget_ms": int(seconds * 1000)}
    return order


def recv_until(sock, timeout, done=None):
    """The bytes `sock` receives until the peer closes, `timeout` passes, or `done(data)` holds."""
    sock.settimeout(timeout)
    data = b""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            chunk = sock.recv(65536)
        except OSError:  # socket.timeout included
            break
        if not chunk:
            break
        data += chunk
        if done and done(data):
            break
    return data


def raw_exchange(port, payload, read_timeout=10, send_in_thread=None):
    """Sends raw bytes, optionally keeps streaming `send_in_thread()` chunks, and returns the raw
    response bytes read until the server closes or `read_timeout` passes."""
    sock = socket.create_connection(("127.0.0.1", port), timeout=read_timeout)
    stop = threading.Event()
    try:
        sock.sendall(payload)
        if send_in_thread is not None:
            def pump():
                try:
                    for chunk in send_in_thread():
                        if stop.is_set():
                            return
                        sock.sendall(chunk)
                except OSError:
                    pass  # the server closed the connection: expected once it has answered
            threading.Thread(target=pump, daemon=True).start()
        return recv_until(sock, read_timeout,
                          lambda data: b"\r\n\r\n" in data and _response_complete(data))
    finally:
        stop.set()
        sock.close()


def _response_complete(data):
    head, _, body = data.partition(b"\r\n\r\n")
    for line in head.split(b"\r\n")[1:]:
        name, _, value = line.partition(b":")
        if name.strip().lower() == b"content-length":
            return len(body) >= int(value.strip())
    return False


def parse_raw_response(data):
    """(status, headers dict lower-cased, body bytes) of a raw HTTP/1.1 response."""
    head, _, body = data.partition(b"\r\n\r\n")
    lines = head.decode("latin-1").split("\r\n")
    status = int(lines[0].split()[1])
    headers = {}
    for line in lines[1:]:
        name, _, value = line.partition(":")
        headers[name.strip().lower()] = value.strip()
    return status, headers, body
