"""The disk fills up while the server writes: its SQLite database on a size-limited tmpfs (as
root; skipped with a plain message otherwise, where tests/service/store/sqlite_db_test.cpp's
VFS shim covers the same with SQLITE_FULL injected), filled by a file until ENOSPC. While full,
POST /v1/orders answers 503 problem+json (`unavailable`, Retry-After), never 500, reads still
answer, the process stays up. Once the file is removed the same Idempotency-Key is accepted,
every accepted job ends succeeded, exactly the accepted jobs exist, and after a clean stop the
file passes PRAGMA integrity_check and a restarted server serves them all."""

import contextlib
import errno
import os
import sqlite3
import subprocess
import unittest

import harness
from harness import small_order

TMPFS_SIZE = "8m"


def fill(directory):
    """Writes one file in `directory` until the filesystem is full; returns its path."""
    path = os.path.join(directory, "filler")
    chunk = b"\0" * 65536
    with open(path, "wb", buffering=0) as f:
        while True:
            try:
                f.write(chunk)
            except OSError as e:
                if e.errno != errno.ENOSPC:
                    raise
                break
    # The last partial chunks: down to single bytes, so no block is left.
    with open(path, "ab", buffering=0) as f:
        for size in (4096, 512, 1):
            try:
                while True:
                    f.write(b"\0" * size)
            except OSError as e:
                if e.errno != errno.ENOSPC:
                    raise
    return path


class DiskFullTest(harness.ServerTestCase):

    def setUp(self):
        super().setUp()
        if os.geteuid() != 0:
            self.skipTest("disk full: needs root to mount a size-limited tmpfs "
                          "(tests/service/store/sqlite_db_test.cpp injects SQLITE_FULL instead)")
        self.small = os.path.join(self.tmp, "small")
        os.mkdir(self.small)
        mount = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=%s,mode=0700" % TMPFS_SIZE,
                                "tmpfs", self.small], capture_output=True, text=True)
        if mount.returncode != 0:
            self.skipTest("disk full: cannot mount a tmpfs here (%s)" % mount.stderr.strip())
        # After tearDown has killed the servers (cleanups run later): unmount.
        self.addCleanup(subprocess.run, ["umount", self.small], capture_output=True)

    def post(self, server, key):
        return server.json_request("POST", "/v1/orders", small_order(key), {"Idempotency-Key": key})

    def test_a_full_disk_is_503_and_the_service_recovers_without_corruption(self):
        db = os.path.join(self.small, "jobs.db")
        server = harness.Server(db, workers=1)
        self.servers.append(server)
        server.start()
        accepted = {}
        for i in range(3):
            status, _, job = self.post(server, "before-%d" % i)
            self.assertEqual(status, 202, job)
            accepted["before-%d" % i] = job["id"]
        for job_id in accepted.values():
            self.assertEqual(server.wait_finished(job_id)["status"], "succeeded")

        filler = fill(self.small)
        refused_key, refused = None, None
        for i in range(500):  # the WAL may take a few commits into its last free blocks
            key = "full-%03d" % i
            status, headers, doc = self.post(server, key)
            self.assertIn(status, (202, 503), doc)  # never a 500
            if status == 202:
                accepted[key] = doc["id"]
                continue
            refused_key, refused = key, (headers, doc)
            break
        self.assertIsNotNone(refused_key, "the full disk never refused a write")
        headers, doc = refused
        self.assertEqual(headers["content-type"], "application/problem+json")
        harness.validate("Problem", doc)
        self.assertEqual(doc["type"], "urn:jampacker:problem:unavailable", doc)
        self.assertIn("full", doc["detail"])
        self.assertIn("retry-after", headers)
        # Still full: refused again, reads answer, the process is up.
        status, _, doc = self.post(server, refused_key)
        self.assertEqual(status, 503, doc)
        status, _, job = server.get_job(accepted["before-0"])
        self.assertEqual((status, job["status"]), (200, "succeeded"))
        self.assertTrue(server.healthy())
        self.assertTrue(server.alive())

        os.remove(filler)  # space is back
        status, headers, doc = self.post(server, refused_key)
        self.assertEqual(status, 202, doc)
        self.assertNotIn("idempotency-replayed", headers, "the refused POST left a job behind")
        accepted[refused_key] = doc["id"]
        for i in range(3):
            status, _, doc = self.post(server, "after-%d" % i)
            self.assertEqual(status, 202, doc)
            accepted["after-%d" % i] = doc["id"]
        # Jobs whose result could not be written while full run again once their lease expires.
        for job_id in accepted.values():
            job = server.wait_finished(job_id, timeout=90)
            self.assertEqual(job["status"], "succeeded", harness.brief(job))
        self.assertEqual(sorted(j["id"] for j in server.list_all()), sorted(accepted.values()))
        self.assertEqual(server.terminate(), 0)

        with contextlib.closing(sqlite3.connect(db)) as conn:
            self.assertEqual(conn.execute("PRAGMA integrity_check").fetchall(), [("ok",)])
        restarted = harness.Server(db, workers=1)
        self.servers.append(restarted)
        restarted.start()
        for key, job_id in accepted.items():
            status, _, job = restarted.get_job(job_id)
            self.assertEqual((status, job["status"], job["order_id"]), (200, "succeeded", key))


if __name__ == "__main__":
    unittest.main()
