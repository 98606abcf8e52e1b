"""The robot executor against the real binary: an order planned, a cell stored, a simulated
execution streamed as NDJSON to its end (every event kind, seqs without gaps), resumed from a seq,
as SSE with Last-Event-ID, expanded to samples at the controller rate (checked here with this
test's own code: joint limits, speeds, the controller period, continuity between segments), a
live execution whose observations the test posts (with Idempotency-Keys), a stored cell named by
an order's options.cell and deleted once no execution uses it, and the problems (404, 409, 422)."""

import http.client
import json
import threading
import unittest

import harness
from harness import validate

ORDER = {"order_id": "PAL-E2E", "bin": {"size": [1200, 800, 1000]},
         "items": [{"sku": "CARTON", "size": [400, 300, 200], "quantity": 4}],
         "options": {"buffer": 0.1}}

# The KR 120 reference cell with an exact arm: simulated boxes land where commanded (and the
# live test posts the commanded poses), so no attempt is a fault and no figure depends on noise.
EXACT = {"sigma_x": 0, "sigma_y": 0, "sigma_yaw_deg": 0, "bias_x": 0, "bias_y": 0,
         "bias_yaw_deg": 0, "drift_x": 0}
CELL = {"reference": "kr120r2500pro", "name": "e2e cell", "error_model": EXACT}

KINDS = {"bin", "segment", "attempt", "sensed", "fault_score", "placed", "done"}


def stream(server, path, headers=None, on_line=None, timeout=120):
    """GETs an NDJSON stream to its end; returns (status, content type, [parsed lines])."""
    conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=timeout)
    try:
        conn.request("GET", path, headers=headers or {})
        resp = conn.getresponse()
        ctype = resp.getheader("Content-Type")
        if resp.status != 200:
            return resp.status, ctype, [json.loads(resp.read())]
        lines = []
        while True:
            raw = resp.readline()
            if not raw:
                break
            if not raw.strip():
                continue  # a keepalive
            line = json.loads(raw)
            lines.append(line)
            if on_line:
                on_line(line)
        return resp.status, ctype, lines
    finally:
        conn.close()


def sse(server, path, headers):
    """GETs an SSE stream to its end; returns [(id, event, data)]."""
    conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=120)
    try:
        conn.request("GET", path, headers=dict(headers, Accept="text/event-stream"))
        resp = conn.getresponse()
        assert resp.status == 200, resp.status
        assert resp.getheader("Content-Type").startswith("text/event-stream")
        events, current = [], {}
        for raw in resp.read().decode().split("\n"):
            if raw.startswith(":"):
                continue
            if not raw:
                if current:
                    events.append((int(current["id"]), current["event"],
                                   json.loads(current["data"])))
                current = {}
                continue
            key, _, value = raw.partition(": ")
            current[key] = value
        return events
    finally:
        conn.close()


class ExecutorTest(harness.ServerTestCase):

    def problem(self, status, doc, code, slug, pointer=None):
        self.assertEqual(status, code, doc)
        validate("Problem", doc)
        self.assertEqual(doc["type"], "urn:jampacker:problem:" + slug, doc)
        if pointer is not None:
            self.assertIn(pointer, [e["pointer"] for e in doc.get("errors", [])], doc)

    def plan_job(self, server):
        status, _, job = server.post_order(ORDER, {"Prefer": "wait=30"})
        self.assertEqual(status, 200, job)
        self.assertEqual(job["status"], "succeeded", job)
        return job

    def cell(self, server, body=CELL):
        status, headers, doc = server.json_request("POST", "/v1/cells", body)
        self.assertEqual(status, 201, doc)
        validate("Cell", doc)
        self.assertEqual(headers["location"], "/v1/cells/" + doc["id"])
        return doc

    def execute(self, server, plan_job_id, body):
        status, headers, doc = server.json_request(
            "POST", "/v1/jobs/%s/executions" % plan_job_id, body)
        self.assertEqual(status, 202, doc)
        validate("Execution", doc)
        self.assertEqual(doc["kind"], "execute")
        self.assertEqual(headers["location"], "/v1/executions/" + doc["id"])
        return doc

    def check_samples(self, cell, lines):
        """Every sampled segment: within the cell's joint limits and speeds, at the controller
        period, and continuous with the segment before it."""
        limits = cell["limits"]
        period = 1.0 / cell["rate_hz"]
        previous = None
        segments = [l for l in lines if l["type"] == "segment"]
        self.assertTrue(segments)
        for line in segments:
            samples = line["segment"]["samples"]
            self.assertNotIn("knots_deg", line["segment"])
            self.assertGreaterEqual(len(samples), 1)
            if previous is not None:
                for j in range(6):
                    self.assertAlmostEqual(samples[0]["q_deg"][j], previous["q_deg"][j], delta=1e-5)
                self.assertGreaterEqual(samples[0]["t"], previous["t"] - 1e-6)
            for k, s in enumerate(samples):
                for j in range(6):
                    self.assertGreaterEqual(s["q_deg"][j], limits["lower_deg"][j] - 1e-6)
                    self.assertLessEqual(s["q_deg"][j], limits["upper_deg"][j] + 1e-6)
                if k == 0:
                    continue
                dt = s["t"] - samples[k - 1]["t"]
                self.assertGreater(dt, 0)
                self.assertLessEqual(dt, period + 1e-6)
                if k < len(samples) - 1:  # the last sample lands on the segment's end
                    self.assertAlmostEqual(dt, period, delta=1e-6)
                for j in range(6):
                    speed = abs(s["q_deg"][j] - samples[k - 1]["q_deg"][j]) / dt
                    self.assertLessEqual(speed, limits["max_speed_deg_s"][j] * 1.001 + 1e-3)
            previous = samples[-1]

    def test_a_simulated_execution_streams_resumes_and_samples(self):
        server = self.start_server()
        job = self.plan_job(server)
        cell = self.cell(server)
        status, _, got = server.json_request("GET", "/v1/cells/" + cell["id"])
        self.assertEqual(status, 200)
        self.assertEqual(got, cell)
        status, _, listing = server.json_request("GET", "/v1/cells?limit=5")
        self.assertEqual(status, 200)
        self.assertIn(cell["id"], [c["id"] for c in listing["cells"]])

        ex = self.execute(server, job["id"],
                          {"cell": cell["id"], "mode": "simulate", "options": {"seed": 3}})
        self.assertEqual(ex["plan_job"], job["id"])
        self.assertEqual(ex["cell"], cell["id"])
        self.assertEqual(ex["mode"], "simulate")
        status, ctype, lines = stream(server, "/v1/executions/%s/trajectory" % ex["id"])
        self.assertEqual(status, 200)
        self.assertTrue(ctype.startswith("application/x-ndjson"), ctype)
        self.assertEqual([l["seq"] for l in lines], list(range(1, len(lines) + 1)))
        kinds = {l["type"] for l in lines}
        self.assertTrue(KINDS <= kinds, kinds)
        work = [l for l in lines if l["type"] != "status"]
        self.assertEqual(work[-1]["type"], "done")
        summary = work[-1]["summary"]
        self.assertEqual(summary["placements"], 4)
        self.assertEqual(sum(1 for l in lines if l["type"] == "placed"), 4)
        for l in lines:
            if l["type"] == "placed":
                self.assertEqual(l["sku"], "CARTON")
        self.assertEqual(lines[-1]["type"], "status")
        self.assertEqual(lines[-1]["status"], "succeeded")

        status, _, doc = server.json_request("GET", "/v1/executions/" + ex["id"])
        self.assertEqual(status, 200)
        validate("Execution", doc)
        self.assertEqual(doc["status"], "succeeded")
        self.assertEqual(doc["result"], summary)
        self.assertEqual(doc["progress"], {"placed": 4, "total": 4})
        status, _, same = server.json_request("GET", "/v1/jobs/" + ex["id"])
        self.assertEqual(same["kind"], "execute")

        # Resumable: after seq k the rest, exactly.
        k = len(lines) // 2
        _, _, rest = stream(server, "/v1/executions/%s/trajectory?after=%d" % (ex["id"], k))
        self.assertEqual(rest, lines[k:])
        # SSE with Last-Event-ID: the same lines as data.
        events = sse(server, "/v1/executions/%s/trajectory" % ex["id"], {"Last-Event-ID": str(k)})
        self.assertEqual([e[0] for e in events], [l["seq"] for l in lines[k:]])
        self.assertEqual([e[1] for e in events], [l["type"] for l in lines[k:]])
        self.assertEqual([e[2] for e in events], lines[k:])
        # Samples at the controller rate, checked with this test's own code.
        _, _, sampled = stream(server, "/v1/executions/%s/trajectory?samples=true" % ex["id"])
        self.assertEqual(len(sampled), len(lines))
        self.check_samples(cell["cell"], sampled)

        # The learned offset is stored with the cell.
        _, _, after = server.json_request("GET", "/v1/cells/" + cell["id"])
        self.assertEqual(after["offset"]["executions"], 1)
        self.assertAlmostEqual(after["offset"]["x"], summary["final_offset"]["x"], delta=1e-6)

        # A reference cell by name; DELETE once finished.
        ex2 = self.execute(server, job["id"], {"cell": "kr150r3100-2", "options": {"frm": False}})
        self.assertEqual(ex2["cell"], "kr150r3100-2")
        done = server.wait_finished(ex2["id"])
        self.assertIn(done["status"], ("succeeded", "failed"))
        status, _, _ = server.request("DELETE", "/v1/executions/" + ex2["id"])
        self.assertEqual(status, 204)
        status, _, doc = server.json_request("GET", "/v1/executions/" + ex2["id"])
        self.problem(status, doc, 404, "not-found")

    def test_a_live_execution_takes_the_cells_observations(self):
        server = self.start_server()
        job = self.plan_job(server)
        cell = self.cell(server)
        ex = self.execute(server, job["id"], {"cell": cell["id"], "mode": "live",
                                              "options": {"observation_timeout_s": 60}})
        path = "/v1/executions/%s/observations" % ex["id"]
        answers = []
        keyed = []  # the first good observation and its Idempotency-Key

        def on_line(line):
            if line["type"] != "observation_awaited":
                return
            body = {"bin": line["bin"], "step": line["step"], "attempt": line["attempt"],
                    "pose": line["commanded"]}
            if not answers:  # the first time, some mistakes first
                wrong = dict(body, step=line["step"] + 1)
                answers.append(server.json_request("POST", path, wrong))
            key = {"Idempotency-Key": "obs-%d-%d-%d" % (line["bin"], line["step"], line["attempt"])}
            answers.append(server.json_request("POST", path, body, key))
            if len(answers) == 2:
                keyed.append((body, key))
                answers.append(server.json_request("POST", path, body))  # a retry: replayed
                other = dict(body, pose=dict(body["pose"], x=body["pose"]["x"] + 0.01))
                answers.append(server.json_request("POST", path, other))

        status, _, lines = stream(server, "/v1/executions/%s/trajectory" % ex["id"],
                                  on_line=on_line)
        self.assertEqual(status, 200)
        self.problem(*answers[0][::2], 409, "not-awaited")
        self.assertEqual(answers[1][0], 202, answers[1])
        validate("ObservationAccepted", answers[1][2])
        self.assertEqual(answers[2][0], 200)
        self.assertEqual(answers[2][1].get("idempotency-replayed"), "true")
        self.problem(*answers[3][::2], 409, "observation-conflict")
        self.assertEqual(sum(1 for l in lines if l["type"] == "observation_awaited"), 4)
        work = [l for l in lines if l["type"] != "status"]
        self.assertEqual(work[-1]["type"], "done")
        self.assertEqual(work[-1]["summary"]["placements"], 4)
        self.assertEqual(work[-1]["summary"]["rectifications"], 0)
        status, _, doc = server.json_request("POST", path, answers[1][2] | {"pose": None})
        self.problem(status, doc, 409, "not-awaited")  # the execution has finished
        # With its Idempotency-Key the first observation is answered as the first time, also
        # now; the key with another body is refused.
        body, key = keyed[0]
        status, headers, doc = server.json_request("POST", path, body, key)
        self.assertEqual(status, 202, doc)
        self.assertEqual(doc, answers[1][2])
        self.assertEqual(headers.get("idempotency-replayed"), "true")
        status, _, doc = server.json_request("POST", path, body | {"pose": None}, key)
        self.problem(status, doc, 422, "idempotency-key-reuse")

    def test_a_stored_cell_plans_orders_and_is_deleted_once_idle(self):
        server = self.start_server()
        cell = self.cell(server)
        order = dict(ORDER, order_id="PAL-CELL", options={"buffer": 0.1, "cell": cell["id"]})
        status, _, job = server.post_order(order, {"Prefer": "wait=30"})
        self.assertEqual(status, 200, job)
        self.assertEqual(job["status"], "succeeded", job)
        self.assertEqual(job["result"]["stats"]["placed"], 4, job)
        ex = self.execute(server, job["id"], {"cell": cell["id"], "mode": "live",
                                              "options": {"observation_timeout_s": 600}})
        path = "/v1/cells/" + cell["id"]
        status, _, doc = server.json_request("DELETE", path)
        self.problem(status, doc, 409, "cell-in-use")
        self.assertIn(ex["id"], doc["detail"])
        status, _, doc = server.json_request("POST", "/v1/executions/%s/cancel" % ex["id"])
        self.assertIn(status, (200, 202), doc)
        self.assertEqual(server.wait_finished(ex["id"])["status"], "canceled")
        status, _, _ = server.request("DELETE", path)
        self.assertEqual(status, 204)
        status, _, doc = server.json_request("GET", path)
        self.problem(status, doc, 404, "not-found")
        status, _, doc = server.json_request("DELETE", path)
        self.problem(status, doc, 404, "not-found")
        status, _, job = server.post_order(dict(order, order_id="PAL-GONE"), {"Prefer": "wait=30"})
        self.assertEqual(job["status"], "failed", job)
        self.assertIn("/options/cell", job["error"])

    def test_a_live_observation_that_never_comes_fails_the_execution(self):
        server = self.start_server()
        job = self.plan_job(server)
        ex = self.execute(server, job["id"], {"cell": CELL, "mode": "live",
                                              "options": {"observation_timeout_s": 0.2}})
        done = server.wait_finished(ex["id"])
        self.assertEqual(done["status"], "failed")
        self.assertIn("manual intervention", done["error"])

    def test_problems(self):
        server = self.start_server()
        job = self.plan_job(server)
        cell = self.cell(server)
        post = lambda pid, body: server.json_request("POST", "/v1/jobs/%s/executions" % pid, body)

        self.problem(*post("jnope", {"cell": cell["id"]})[::2], 404, "not-found")
        self.problem(*post(job["id"], {"cell": "cnope"})[::2], 422, "validation", "/cell")
        self.problem(*post(job["id"], {})[::2], 422, "validation", "/cell")
        self.problem(*post(job["id"], {"cell": cell["id"], "mode": "fly"})[::2], 422,
                     "validation", "/mode")
        self.problem(*post(job["id"], {"cell": cell["id"], "options": {"frm": {"window": 0}}})[::2],
                     422, "validation", "/options/frm/window")
        self.problem(*post(job["id"], {"cell": {"reference": "kr120r2500pro", "rate_hz": 1}})[::2],
                     422, "validation", "/cell/rate_hz")
        status, _, doc = server.request("POST", "/v1/jobs/%s/executions" % job["id"], "{",
                                        {"Content-Type": "application/json"})
        self.assertEqual(status, 400)

        ex = self.execute(server, job["id"], {"cell": cell["id"]})
        # An execution is no plan job; a pack job is no execution.
        self.problem(*post(ex["id"], {"cell": cell["id"]})[::2], 409, "no-plan")
        status, _, doc = server.json_request("GET", "/v1/executions/" + job["id"])
        self.problem(status, doc, 404, "not-found")
        # Observations: simulate mode, unknown execution, bad body.
        obs = {"step": 0, "attempt": 0, "pose": {"x": 0, "y": 0, "z": 0, "yaw_deg": 0}}
        observations = "/v1/executions/%s/observations" % ex["id"]
        status, _, doc = server.json_request("POST", observations, obs)
        self.problem(status, doc, 409, "not-live")
        status, _, doc = server.json_request("POST", "/v1/executions/jnope/observations", obs)
        self.problem(status, doc, 404, "not-found")
        bad = dict(obs, pose={"x": 500, "y": 0, "z": 0, "yaw_deg": 0})
        status, _, doc = server.json_request("POST", observations, bad)
        self.problem(status, doc, 422, "validation", "/pose/x")
        # Cells.
        status, _, doc = server.json_request("POST", "/v1/cells", {"reference": "kr6"})
        self.problem(status, doc, 422, "validation", "/reference")
        status, _, doc = server.json_request("GET", "/v1/cells/cnope")
        self.problem(status, doc, 404, "not-found")
        status, _, doc = server.json_request("GET", "/v1/cells?limit=0")
        self.problem(status, doc, 400, "bad-request", "/query/limit")
        # The stream's query.
        status, _, doc = server.json_request(
            "GET", "/v1/executions/%s/trajectory?after=x" % ex["id"])
        self.problem(status, doc, 400, "bad-request", "/query/after")
        server.wait_finished(ex["id"])
        status, _, doc = server.json_request("POST", "/v1/executions/%s/cancel" % ex["id"])
        self.problem(status, doc, 409, "not-cancelable")


if __name__ == "__main__":
    unittest.main()
