"""API keys and tenants against the real server: `jampacker keys` on the server's database,
`serve --require-keys` with two tenant keys and an admin key (401, 404 to the other tenant,
admin's view and /metrics, revocation while running), the per-key rate limit (429 +
Retry-After), and the server without keys: as before, on loopback by default."""

import json
import os
import subprocess
import time

import harness
from harness import small_order, validate


def keys_cli(db, *args):
    """Runs `jampacker keys ARGS --db DB`; returns (exit code, stdout, stderr)."""
    run = subprocess.run([harness.BINARY, "keys", *args, "--db", db], capture_output=True,
                         timeout=60)
    return run.returncode, run.stdout.decode(), run.stderr.decode()


def bearer(key):
    return {"Authorization": "Bearer " + key}


class KeysTest(harness.ServerTestCase):

    def make_key(self, db, name, scope):
        code, out, err = keys_cli(db, "create", "--name", name, "--scope", scope)
        self.assertEqual(code, 0, err)
        key = out.strip()
        self.assertRegex(key, r"^jpk_[0-9a-f]{64}$")
        return key

    def wait_finished(self, server, job_id, key, timeout=60):
        deadline = time.monotonic() + timeout
        while True:
            status, _, job = server.json_request("GET", "/v1/jobs/" + job_id, headers=bearer(key))
            self.assertEqual(status, 200, job)
            if job["status"] in harness.FINISHED:
                return job
            self.assertLess(time.monotonic(), deadline, "job %s never finished" % job_id)
            time.sleep(0.05)

    def list_ids(self, server, key):
        status, _, page = server.json_request("GET", "/v1/jobs?limit=100", headers=bearer(key))
        self.assertEqual(status, 200, page)
        return [j["id"] for j in page["jobs"]]

    def test_two_tenants_an_admin_and_a_revocation(self):
        db = os.path.join(self.tmp, "jobs.db")
        a = self.make_key(db, "tenant-a", "orders")
        b = self.make_key(db, "tenant-b", "orders")
        root = self.make_key(db, "ops", "admin")
        code, out, err = keys_cli(db, "list", "--json")
        self.assertEqual(code, 0, err)
        listed = json.loads(out)
        self.assertEqual([k["name"] for k in listed], ["tenant-a", "tenant-b", "ops"])
        self.assertEqual([k["scope"] for k in listed], ["orders", "orders", "admin"])
        self.assertTrue(all(k["revoked_at"] is None for k in listed))
        self.assertNotIn(a, out, "keys list never shows a key")
        with open(db, "rb") as f:
            self.assertNotIn(a.encode(), f.read(), "only the key's digest is stored")

        server = self.start_server(extra=("--require-keys", "--rate-limit-rps", "1000",
                                          "--rate-limit-burst", "1000"))
        # No key, a wrong key: 401 with a Bearer challenge. Health stays open (start_server
        # already waited on /readyz without a key).
        status, headers, doc = server.post_order(small_order("PO-none"))
        self.assertEqual(status, 401, doc)
        self.assertTrue(headers["content-type"].startswith("application/problem+json"))
        self.assertEqual(headers["www-authenticate"], 'Bearer realm="jampacker"')
        status, headers, _ = server.json_request("GET", "/v1/jobs", headers=bearer("jpk_" + "0" * 64))
        self.assertEqual(status, 401)
        self.assertIn('error="invalid_token"', headers["www-authenticate"])
        self.assertTrue(server.healthy())

        status, _, job = server.post_order(small_order("PO-a"), headers=bearer(a))
        self.assertEqual(status, 202, job)
        validate("Job", job)
        a_job = job["id"]
        status, _, job = server.post_order(small_order("PO-b"), headers=bearer(b))
        self.assertEqual(status, 202, job)
        b_job = job["id"]
        done = self.wait_finished(server, a_job, a)
        self.assertEqual(done["status"], "succeeded", harness.brief(done))
        self.check_plan(small_order("PO-a"), done["result"])

        # b: a's job does not exist for it, in every form; its own listing is its own.
        unknown = "j" + "0" * 32
        for method, path in (("GET", "/v1/jobs/%s"), ("GET", "/v1/jobs/%s/events"),
                             ("GET", "/v1/jobs/%s/packlist.xml"), ("POST", "/v1/jobs/%s/cancel"),
                             ("DELETE", "/v1/jobs/%s")):
            hidden = server.json_request(method, path % a_job, headers=bearer(b))
            missing = server.json_request(method, path % unknown, headers=bearer(b))
            self.assertEqual(hidden[0], 404, (method, path, hidden))
            self.assertEqual(missing[0], 404, (method, path, missing))
            self.assertEqual(hidden[2]["detail"].replace(a_job, unknown), missing[2]["detail"])
        self.assertEqual(self.list_ids(server, a), [a_job])
        self.assertEqual(self.list_ids(server, b), [b_job])
        self.assertEqual(self.list_ids(server, root), [b_job, a_job])
        status, _, doc = server.json_request("GET", "/v1/jobs/" + a_job, headers=bearer(root))
        self.assertEqual(status, 200, doc)

        # Sessions and cells are their creator's too.
        status, _, cell = server.json_request("POST", "/v1/cells", {"reference": "kr120r2500pro"},
                                              headers=bearer(a))
        self.assertEqual(status, 201, cell)
        self.assertEqual(server.json_request("GET", "/v1/cells/" + cell["id"], headers=bearer(b))[0], 404)
        self.assertEqual(server.json_request("GET", "/v1/cells", headers=bearer(b))[2]["cells"], [])

        # /metrics: admin only.
        self.assertEqual(server.request("GET", "/metrics", headers=bearer(a))[0], 403)
        status, headers, body = server.request("GET", "/metrics", headers=bearer(root))
        self.assertEqual(status, 200)
        self.assertIn(b"jampacker_", body)
        self.assertEqual(server.request("GET", "/metrics")[0], 401)

        # A revocation by the CLI, on the running server's database, holds at once.
        code, _, err = keys_cli(db, "revoke", "tenant-b")
        self.assertEqual(code, 0, err)
        self.assertEqual(server.json_request("GET", "/v1/jobs", headers=bearer(b))[0], 401)
        self.assertEqual(server.json_request("GET", "/v1/jobs", headers=bearer(a))[0], 200)
        code, out, _ = keys_cli(db, "list", "--json")
        self.assertIsNotNone(json.loads(out)[1]["revoked_at"])

        # The same database without keys: as before keys, everyone sees every job.
        self.assertEqual(server.terminate(), 0)
        open_server = self.start_server(db_name="jobs.db")
        ids = [j["id"] for j in open_server.list_all()]
        self.assertEqual(sorted(ids), sorted([a_job, b_job]))

    def test_each_key_is_rate_limited_with_retry_after(self):
        db = os.path.join(self.tmp, "jobs.db")
        a = self.make_key(db, "a", "orders")
        b = self.make_key(db, "b", "orders")
        server = self.start_server(extra=("--require-keys", "--rate-limit-rps", "1",
                                          "--rate-limit-burst", "5"))
        # 30 requests exceed 5 + 1 a second unless each took over half a second: a 429 comes.
        limited = None
        for _ in range(30):
            status, headers, doc = server.json_request("GET", "/v1/jobs", headers=bearer(a))
            if status == 429:
                limited = (headers, doc)
                break
            self.assertEqual(status, 200, doc)
        self.assertIsNotNone(limited, "30 requests at 1 a second (burst 5) were never limited")
        headers, doc = limited
        self.assertTrue(headers["content-type"].startswith("application/problem+json"))
        self.assertEqual(doc["type"], "urn:jampacker:problem:rate-limited")
        self.assertGreaterEqual(int(headers["retry-after"]), 1)
        # Another key has its own bucket; health is never limited.
        self.assertEqual(server.json_request("GET", "/v1/jobs", headers=bearer(b))[0], 200)
        self.assertTrue(server.healthy())

    def test_without_keys_the_server_is_as_before_and_on_loopback(self):
        server = harness.Server(os.path.join(self.tmp, "jobs.db"))
        host = server.args.index("--host")
        del server.args[host:host + 2]  # the default address
        self.servers.append(server)
        server.start()
        listening = [json.loads(line) for line in server.log if '"listening"' in line]
        self.assertEqual(listening[0]["host"], "127.0.0.1")
        self.assertFalse(listening[0]["require_keys"])
        status, _, job = server.post_order(small_order("PO-open"), headers=bearer("jpk_ignored"))
        self.assertEqual(status, 202, job)
        self.assertEqual(server.get_job(job["id"])[0], 200)
        self.assertEqual(server.request("GET", "/metrics")[0], 200)

    def test_bad_key_commands_and_flags_are_refused(self):
        db = os.path.join(self.tmp, "jobs.db")
        for args in (("create", "--name", "x"), ("create", "--name", "x", "--scope", "root"),
                     ("create", "--name", "bad name", "--scope", "orders"),
                     ("create", "--name", "x" * 65, "--scope", "orders"),
                     ("revoke", "knope"), ("rotate",), ()):
            code, _, err = keys_cli(db, *args)
            self.assertEqual(code, 2, (args, err))
        self.make_key(db, "x", "orders")
        code, _, err = keys_cli(db, "create", "--name", "x", "--scope", "admin")
        self.assertEqual(code, 2, "an active key already has the name: " + err)
        run = subprocess.run([harness.BINARY, "serve", "--require-keys", "--store", "memory"],
                             capture_output=True, timeout=60)
        self.assertEqual(run.returncode, 2, run.stderr)
        self.assertIn(b"--require-keys", run.stderr)


if __name__ == "__main__":
    import unittest
    unittest.main()
