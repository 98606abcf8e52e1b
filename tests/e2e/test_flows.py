"""The README's curl flows against the real server: post, poll, wait, list, cancel, delete, events."""

import http.client
import json
import os
import re
import shutil
import subprocess
import time
import unittest

import harness
from harness import big_order, small_order, validate


class FlowTest(harness.ServerTestCase):

    def test_post_then_poll_until_succeeded(self):
        server = self.start_server()
        order = small_order("PO-poll")
        status, headers, job = server.post_order(order)
        self.assertEqual(status, 202, job)
        self.assertTrue(headers["content-type"].startswith("application/json"), headers)
        validate("Job", job)
        self.assertEqual(job["status"], "queued")
        self.assertEqual(job["order_id"], "PO-poll")
        self.assertEqual(job["progress"]["total"], 5)
        self.assertIsNone(job["finished_at"])
        self.assertNotIn("result", job)
        self.assertEqual(headers["location"], "/v1/jobs/" + job["id"])
        self.assertEqual(headers["retry-after"], "1")
        self.assertTrue(headers.get("x-request-id"), headers)

        done = server.wait_finished(job["id"])
        self.assertEqual(done["status"], "succeeded", done)
        validate("Job", done)
        plan = done["result"]
        self.assertEqual(plan["order_id"], "PO-poll")
        self.assertEqual(plan["stats"]["units"], 5)
        self.assertEqual(plan["stats"]["placed"], 5)
        self.assertEqual(done["progress"], {"placed": 5, "total": 5})
        self.assertIsNotNone(done["started_at"])
        self.assertIsNotNone(done["finished_at"])
        self.assertGreaterEqual(done["attempts"], 1)
        self.check_plan(order, plan)

        # ETag / If-None-Match; no Retry-After once finished.
        status, headers, _ = server.request("GET", "/v1/jobs/" + job["id"])
        etag = headers["etag"]
        self.assertRegex(etag, r'^"%s\.[0-9]+"$' % job["id"])
        self.assertNotIn("retry-after", headers)
        status, headers, body = server.request("GET", "/v1/jobs/" + job["id"], headers={"If-None-Match": etag})
        self.assertEqual(status, 304)
        self.assertEqual(body, b"")
        status, _, _ = server.request("GET", "/v1/jobs/" + job["id"], headers={"If-None-Match": '"other.1"'})
        self.assertEqual(status, 200)

    def test_prefer_wait_returns_the_plan_in_one_call(self):
        server = self.start_server()
        order = small_order("PO-wait", planner="ep-ffd")
        status, headers, job = server.post_order(order, headers={"Prefer": "wait=10"})
        self.assertEqual(status, 200, job)
        self.assertEqual(headers.get("preference-applied"), "wait=10")
        self.assertEqual(headers["location"], "/v1/jobs/" + job["id"])
        validate("Job", job)
        self.assertEqual(job["status"], "succeeded")
        self.assertEqual(job["result"]["planner"], "ep-ffd")
        self.check_plan(order, job["result"])

    def test_every_registered_planner_is_reachable_over_http(self):
        server = self.start_server()
        # The server's own list (the core's registry) must be the documented enum.
        status, _, problem = server.post_order(small_order("PO-no-such-planner", planner="greedy"))
        self.assertEqual(status, 422, problem)
        errors = [e for e in problem["errors"] if e["pointer"] == "/planner"]
        self.assertEqual(len(errors), 1, problem)
        listed = re.fullmatch(r"must be one of ([a-z, -]+)", errors[0]["message"])
        self.assertIsNotNone(listed, problem)
        names = listed.group(1).split(", ")
        documented = harness.openapi_spec()["components"]["schemas"]["Planner"]["enum"]
        self.assertEqual(names, documented)
        self.assertIn("auto", names)
        for name in names:
            order = small_order("PO-planner-" + name, planner=name)
            status, _, job = server.post_order(order)
            self.assertEqual(status, 202, job)
            done = server.wait_finished(job["id"])
            self.assertEqual(done["status"], "succeeded", done)
            self.assertEqual(done["result"]["planner"], name)
            self.check_plan(order, done["result"])

    def test_list_pages_newest_first_and_filters_by_status(self):
        server = self.start_server()
        ids = []
        for i in range(7):
            status, _, job = server.post_order(small_order("PO-list-%d" % i))
            self.assertEqual(status, 202)
            ids.append(job["id"])
        for job_id in ids:
            server.wait_finished(job_id)

        seen, token, pages = [], None, 0
        while True:
            path = "/v1/jobs?limit=3" + ("&page_token=" + token if token else "")
            status, _, page = server.json_request("GET", path)
            self.assertEqual(status, 200, page)
            validate("JobPage", page)
            self.assertLessEqual(len(page["jobs"]), 3)
            seen.extend(j["id"] for j in page["jobs"])
            pages += 1
            token = page["next_page_token"]
            if token is None:
                break
            self.assertIsInstance(token, str)
        self.assertEqual(pages, 3)
        self.assertEqual(seen, list(reversed(ids)), "newest first, each job exactly once")

        status, _, page = server.json_request("GET", "/v1/jobs")
        self.assertEqual(status, 200)
        self.assertEqual(len(page["jobs"]), 7, "default limit 20")
        self.assertIsNone(page["next_page_token"])

        for state, expected in (("succeeded", 7), ("queued", 0), ("canceled", 0)):
            jobs = server.list_all(status=state)
            self.assertEqual(len(jobs), expected, state)
            self.assertTrue(all(j["status"] == state for j in jobs))

    def test_cancel_queued_and_running_jobs_then_delete(self):
        # One worker and a generous budget: the big order runs while the next one waits.
        server = self.start_server(workers=1, extra=["--job-time-budget-ms", "120000"])
        status, _, running = server.post_order(big_order("PO-big"))
        self.assertEqual(status, 202, running)
        status, _, queued = server.post_order(small_order("PO-queued"))
        self.assertEqual(status, 202, queued)
        server.wait_status(running["id"], "running")

        # Queued -> canceled at once.
        status, _, job = server.json_request("POST", "/v1/jobs/%s/cancel" % queued["id"])
        self.assertEqual(status, 200, job)
        validate("Job", job)
        self.assertEqual(job["status"], "canceled")
        self.assertIsNotNone(job["finished_at"])
        self.assertTrue(job.get("error"), job)

        # Running -> 202, then canceled by its worker at the next progress tick.
        status, _, job = server.json_request("POST", "/v1/jobs/%s/cancel" % running["id"])
        self.assertEqual(status, 202, job)
        validate("Job", job)
        self.assertEqual(job["status"], "running")
        done = server.wait_finished(running["id"], timeout=30)
        self.assertEqual(done["status"], "canceled", done)
        self.assertNotIn("result", done)

        # Finished jobs cannot be canceled again, but can be deleted (once).
        for job_id in (queued["id"], running["id"]):
            status, headers, problem = server.json_request("POST", "/v1/jobs/%s/cancel" % job_id)
            self.assertEqual(status, 409, problem)
            self.assertEqual(problem["type"], "urn:jampacker:problem:not-cancelable")
            status, _, body = server.request("DELETE", "/v1/jobs/" + job_id)
            self.assertEqual(status, 204, body)
            self.assertEqual(body, b"")
            status, _, problem = server.json_request("GET", "/v1/jobs/" + job_id)
            self.assertEqual(status, 404, problem)
            status, _, problem = server.json_request("DELETE", "/v1/jobs/" + job_id)
            self.assertEqual(status, 404, problem)

        # The worker is free again: a new order still completes.
        status, _, job = server.post_order(small_order("PO-after"), headers={"Prefer": "wait=20"})
        self.assertEqual(status, 200, job)
        self.assertEqual(job["status"], "succeeded")

    def test_delete_unfinished_job_is_refused(self):
        server = self.start_server(workers=1, extra=["--job-time-budget-ms", "120000"])
        _, _, running = server.post_order(big_order("PO-big-del"))
        _, _, queued = server.post_order(small_order("PO-q-del"))
        server.wait_status(running["id"], "running")
        for job_id in (running["id"], queued["id"]):
            status, headers, problem = server.json_request("DELETE", "/v1/jobs/" + job_id)
            self.assertEqual(status, 409, problem)
            self.assertTrue(headers["content-type"].startswith("application/problem+json"))
            self.assertEqual(problem["type"], "urn:jampacker:problem:not-deletable")
            validate("Problem", problem)
        server.json_request("POST", "/v1/jobs/%s/cancel" % running["id"])
        server.wait_finished(running["id"], timeout=30)

    def test_events_stream_until_the_job_finishes(self):
        server = self.start_server()
        order = small_order("PO-events", quantity=30)
        _, _, job = server.post_order(order)
        events = read_sse(server, "/v1/jobs/%s/events" % job["id"])
        self.assertGreaterEqual(len(events), 1)
        versions = [int(e["id"]) for e in events]
        self.assertEqual(versions, sorted(set(versions)), "versions strictly increase")
        for e in events:
            self.assertIn(e["event"], ("status", "best"))
            if e["event"] == "best":  # a best-so-far plan's summary, never the plan itself
                self.assertEqual(set(e["data"]), {"bins", "placed", "utilization"})
                continue
            validate("JobSummary", e["data"])
            self.assertNotIn("result", e["data"])
        statuses = [e["data"]["status"] for e in events if e["event"] == "status"]
        self.assertEqual(events[-1]["event"], "status")
        self.assertEqual(statuses[-1], "succeeded")
        self.assertTrue(all(s not in harness.FINISHED for s in statuses[:-1]))

        final = server.wait_finished(job["id"])
        self.check_plan(order, final["result"])

        # Replaying: Last-Event-ID skips what the client has seen; current version closes at once.
        replay = read_sse(server, "/v1/jobs/%s/events" % job["id"])
        self.assertEqual(len(replay), 1)
        self.assertEqual(replay[0]["data"]["status"], "succeeded")
        started = time.monotonic()
        nothing = read_sse(server, "/v1/jobs/%s/events" % job["id"],
                           headers={"Last-Event-ID": str(versions[-1])})
        self.assertEqual(nothing, [])
        self.assertLess(time.monotonic() - started, 5)

    def test_events_send_keepalives_while_nothing_changes(self):
        server = self.start_server(workers=1, extra=["--sse-heartbeat-ms", "200",
                                                     "--job-time-budget-ms", "120000"])
        _, _, blocker = server.post_order(big_order("PO-blocker", units=200000))
        _, _, job = server.post_order(small_order("PO-keepalive"))
        server.wait_status(blocker["id"], "running")
        conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=10)
        try:
            # The small job stays queued behind the blocker: its stream has nothing but keepalives.
            conn.request("GET", "/v1/jobs/%s/events" % job["id"])
            resp = conn.getresponse()
            self.assertEqual(resp.status, 200)
            keepalives, started = 0, time.monotonic()
            while keepalives < 3 and time.monotonic() - started < 5:
                line = resp.fp.readline().decode()
                if line.startswith(": keepalive"):
                    keepalives += 1
            self.assertGreaterEqual(keepalives, 3, "3 keepalive comments within 5 s at 200 ms")
        finally:
            conn.close()
        server.json_request("POST", "/v1/jobs/%s/cancel" % blocker["id"])
        self.assertEqual(server.wait_finished(job["id"], timeout=30)["status"], "succeeded")

    def test_prefer_wait_gives_up_after_n_seconds(self):
        server = self.start_server(workers=1, extra=["--job-time-budget-ms", "120000"])
        _, _, running = server.post_order(big_order("PO-busy"))
        started = time.monotonic()
        status, headers, job = server.post_order(small_order("PO-waits"), headers={"Prefer": "wait=1"})
        elapsed = time.monotonic() - started
        self.assertEqual(status, 202, job)
        self.assertNotIn("preference-applied", headers)
        self.assertIn(job["status"], ("queued", "running"))
        self.assertGreaterEqual(elapsed, 0.9)
        self.assertLess(elapsed, 4)
        server.json_request("POST", "/v1/jobs/%s/cancel" % running["id"])
        self.assertEqual(server.wait_finished(job["id"], timeout=30)["status"], "succeeded")

    def test_full_queue_answers_503_with_retry_after(self):
        server = self.start_server(workers=1, extra=["--max-queue", "2", "--job-time-budget-ms", "120000"])
        _, _, running = server.post_order(big_order("PO-full-running"))
        server.wait_status(running["id"], "running")
        for i in range(2):
            status, _, job = server.post_order(small_order("PO-full-%d" % i))
            self.assertEqual(status, 202, job)
        status, headers, body = server.request("POST", "/v1/orders", small_order("PO-full-x"))
        self.assertEqual(status, 503, body)
        self.assertTrue(headers["content-type"].startswith("application/problem+json"))
        problem = json.loads(body)
        validate("Problem", problem)
        self.assertEqual(problem["type"], "urn:jampacker:problem:queue-full")
        self.assertRegex(headers.get("retry-after", ""), r"^[0-9]+$")
        server.json_request("POST", "/v1/jobs/%s/cancel" % running["id"])
        server.wait_finished(running["id"], timeout=30)

    def test_events_of_an_unknown_job(self):
        server = self.start_server()
        status, headers, problem = server.json_request("GET", "/v1/jobs/j000000000000000000000000/events")
        self.assertEqual(status, 404)
        self.assertEqual(problem["type"], "urn:jampacker:problem:not-found")

    def test_operational_routes(self):
        server = self.start_server(workers=2)
        status, headers, doc = server.json_request("GET", "/healthz")
        self.assertEqual((status, doc), (200, {"status": "ok"}))
        validate("Health", doc)
        status, _, doc = server.json_request("GET", "/readyz")
        self.assertEqual(status, 200, doc)
        validate("Readiness", doc)
        self.assertEqual(doc, {"status": "ready", "workers": 2})

        server.post_order(small_order("PO-metrics"), headers={"Prefer": "wait=10"})
        status, headers, body = server.request("GET", "/metrics")
        self.assertEqual(status, 200)
        self.assertTrue(headers["content-type"].startswith("text/plain"), headers)
        text = body.decode()
        self.assertRegex(text, r"(?m)^jampacker_workers_total 2(\.0)?$")
        for name in ("jampacker_http_requests_total", "jampacker_http_request_duration_seconds",
                     "jampacker_jobs", "jampacker_queue_depth", "jampacker_workers_busy",
                     "jampacker_workers_total"):
            self.assertIn(name, text)
        self.assertIn('route="/v1/orders"', text)
        self.assertNotIn('route="/v1/jobs/j', text, "routes are templates, never raw paths")

        status, headers, body = server.request("GET", "/openapi.yaml")
        self.assertEqual(status, 200)
        self.assertTrue(headers["content-type"].startswith("application/yaml"), headers)
        with open(harness.OPENAPI_PATH, "rb") as f:
            self.assertEqual(body, f.read(), "the served document is the repository's openapi.yaml")

    def test_ready_while_every_worker_is_busy(self):
        """A pool busy packing is alive: /readyz must not flap under CPU load."""
        server = self.start_server(workers=1, extra=["--job-time-budget-ms", "120000"])
        _, _, job = server.post_order(big_order("PO-busy", units=20000))
        server.wait_status(job["id"], "running")
        for _ in range(5):
            status, _, doc = server.json_request("GET", "/readyz")
            self.assertEqual((status, doc), (200, {"status": "ready", "workers": 1}))
        server.request("POST", "/v1/jobs/%s/cancel" % job["id"])
        server.wait_finished(job["id"], timeout=60)

    def test_check_reads_the_body_of_get_job(self):
        """`jampacker check ORDER JOB` takes what GET /v1/jobs/{id} returns, and says so."""
        server = self.start_server()
        order = small_order("PO-check-job")
        _, _, job = server.post_order(order)
        server.wait_finished(job["id"])
        status, _, body = server.request("GET", "/v1/jobs/" + job["id"])
        self.assertEqual(status, 200)
        order_path = os.path.join(self.tmp, "order.json")
        job_path = os.path.join(self.tmp, "job.json")
        with open(order_path, "w") as f:
            json.dump(order, f)
        with open(job_path, "wb") as f:
            f.write(body)
        run = subprocess.run([harness.BINARY, "check", order_path, job_path], capture_output=True,
                             timeout=60)
        out, err = run.stdout.decode(), run.stderr.decode()
        self.assertEqual(run.returncode, 0, out + err)
        self.assertTrue(out.startswith("plan is valid: "), out)
        self.assertIn("check: read the plan from the job document's /result (job %s)"
                      % job["id"], err)
        # The same document, tampered inside its result: the violation points into /result.
        doc = json.loads(body)
        placements = doc["result"]["bins"][0]["placements"]
        placements[1]["position"] = placements[0]["position"]
        with open(job_path, "w") as f:
            json.dump(doc, f)
        run = subprocess.run([harness.BINARY, "check", order_path, job_path], capture_output=True,
                             timeout=60)
        self.assertEqual(run.returncode, 3, run.stdout + run.stderr)
        self.assertIn(b"/result/bins/0/placements/1: overlaps /result/bins/0/placements/0\n",
                      run.stdout)

    def test_readme_examples_match_the_server(self):
        """The README's problem example is what the server sends, and its JOB_ID one-liner
        captures the id of the job it creates."""
        with open(os.path.join(harness.SOURCE_DIR, "README.md")) as f:
            readme = f.read()
        server = self.start_server()
        blocks = re.findall(r"```json\n(.*?)```", readme, re.S)
        example = [json.loads(b) for b in blocks if "urn:jampacker:problem:validation" in b]
        self.assertEqual(len(example), 1, "one validation problem example in README.md")
        status, _, problem = server.post_order({"bin": {"size": [1, 1, 0]},
                                                "items": [{"sku": "A"}]})
        self.assertEqual(status, 422, problem)
        for key in ("type", "title", "status"):
            self.assertEqual(example[0][key], problem[key], key)
        self.assertEqual(sorted(example[0]), sorted(problem))

        capture = re.search(r"^(JOB_ID=\$\(curl .*?\|p'\))$", readme, re.S | re.M)
        self.assertIsNotNone(capture, "README.md shows how to capture JOB_ID")
        if shutil.which("curl") is None:
            self.skipTest("curl is not installed (scripts/deps.sh test installs it)")
        script = capture.group(1).replace("127.0.0.1:8080", "127.0.0.1:%d" % server.port)
        run = subprocess.run(["bash", "-c", script + '\nprintf %s "$JOB_ID"'],
                             cwd=harness.SOURCE_DIR, capture_output=True, timeout=60)
        job_id = run.stdout.decode()
        self.assertRegex(job_id, r"^j[0-9a-f]+$", run.stderr.decode())
        status, _, job = server.get_job(job_id)
        self.assertEqual(status, 200, job)
        self.assertEqual(job["order_id"], "WEB-1042")
        # Weights have a stated unit where the contract defines them.
        schemas = harness.openapi_spec()["components"]["schemas"]
        self.assertIn("kilograms", schemas["Item"]["properties"]["weight"]["description"])
        self.assertIn("kilograms", schemas["Bin"]["properties"]["max_weight"]["description"])
        self.assertIn("**Weights are kilograms**", readme)

    def test_request_id_is_echoed_or_generated(self):
        server = self.start_server()
        _, headers, _ = server.request("GET", "/healthz", headers={"X-Request-Id": "client-req-42"})
        self.assertEqual(headers.get("x-request-id"), "client-req-42")
        _, headers, _ = server.request("GET", "/healthz", headers={"X-Request-Id": "x" * 200})
        self.assertTrue(headers.get("x-request-id"))
        self.assertNotEqual(headers["x-request-id"], "x" * 200)
        _, headers, _ = server.request("GET", "/v1/nothing")
        self.assertTrue(headers.get("x-request-id"), "errors carry X-Request-Id too")


def read_sse(server, path, headers=None, timeout=60):
    """Reads a whole event stream (until the server closes it) into [{id, event, data}]."""
    conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=timeout)
    try:
        conn.request("GET", path, headers=headers or {})
        resp = conn.getresponse()
        assert resp.status == 200, (resp.status, resp.read())
        assert resp.getheader("content-type", "").startswith("text/event-stream"), resp.getheaders()
        events, current = [], {}
        for raw in resp:
            line = raw.decode("utf-8").rstrip("\r\n")
            if line == "":
                if "data" in current:
                    current["data"] = json.loads(current["data"])
                    events.append(current)
                current = {}
            elif line.startswith(":"):
                continue  # keepalive comment
            else:
                field, _, value = line.partition(":")
                value = value[1:] if value.startswith(" ") else value
                current[field] = current[field] + "\n" + value if field == "data" and field in current else value
        return events
    finally:
        conn.close()


if __name__ == "__main__":
    unittest.main()
