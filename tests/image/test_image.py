"""The built image, run the way its users run it: the image's own command, as the image's USER,
under `buildah run --isolation=chroot` (podman run cannot set rlimits on these machines) with a
host directory as the /data volume and the host's network.

Environment (set by scripts/image.sh, which builds the image and makes the container):
JAMPACKER_IMAGE (the image), JAMPACKER_IMAGE_CONTAINER (a buildah container of it, whose
open-files limit allows the connection tests). Reuses the e2e harness and its connection tests.
"""

import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "e2e"))
import harness  # noqa: E402
import test_connections  # noqa: E402
from harness import small_order, validate  # noqa: E402

BUILDAH = ["buildah", "--storage-driver=vfs"]
IMAGE = os.environ.get("JAMPACKER_IMAGE", "")
CONTAINER = os.environ.get("JAMPACKER_IMAGE_CONTAINER", "")
VOLUME = "/data"

config = None  # the image's Docker config (Cmd, User, Healthcheck, ...)
user_ids = None  # (uid, gid) of the image's USER


def setUpModule():
    global config, user_ids
    if not IMAGE or not CONTAINER:
        raise unittest.SkipTest("run by scripts/image.sh (JAMPACKER_IMAGE, JAMPACKER_IMAGE_CONTAINER)")
    inspected = json.loads(subprocess.run(BUILDAH + ["inspect", "--type", "image", IMAGE],
                                          capture_output=True, check=True).stdout)
    config = inspected["Docker"]["config"]
    ids = in_image(["id", "-u", config["User"]]), in_image(["id", "-g", config["User"]])
    user_ids = tuple(int(run.stdout) for run in ids)
    test_connections.setUpModule()  # the test process holds thousands of sockets


def run_in_image_args(args, volume=None):
    """The command line that runs `args` in the test container as the image's USER, with the
    host directory `volume` mounted at /data."""
    cmd = BUILDAH + ["run", "--isolation=chroot", "--network=host", "--user", config["User"]]
    if volume is not None:
        cmd += ["--volume", volume + ":" + VOLUME]
    return cmd + [CONTAINER, "--"] + list(args)


def in_image(args, volume=None):
    """Runs `args` in the image; returns the CompletedProcess, raises when it exits non-zero."""
    run = subprocess.run(run_in_image_args(args, volume), capture_output=True, timeout=60)
    if run.returncode != 0:
        raise AssertionError("%s exited %d in the image:\n%s\n%s"
                             % (args, run.returncode, run.stdout.decode(errors="replace"),
                                run.stderr.decode(errors="replace")))
    return run


def option(args, name):
    return args[args.index(name) + 1]


def with_option(args, name, value):
    args = list(args)
    args[args.index(name) + 1] = value
    return args


def descendants(pid):
    """Every process below `pid` (buildah run -> chroot runtime -> exec -> the command)."""
    children = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open("/proc/%s/stat" % entry) as f:
                    # pid (comm) state ppid ...: comm may hold spaces, so split after ')'.
                    ppid = int(f.read().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            children.setdefault(ppid, []).append(int(entry))
    found, unvisited = [], [pid]  # a depth-first walk of the process tree
    while unvisited:
        for child in children.get(unvisited.pop(), []):
            found.append(child)
            unvisited.append(child)
    return found


class ImageServer(harness.Server):
    """`jampacker serve` in the image: `command` (the image's CMD, or the harness's server
    arguments) with its database in the host directory `volume`, mounted at /data."""

    def __init__(self, volume, command):
        super().__init__(os.path.join(volume, os.path.basename(option(command, "--db"))))
        self.args = run_in_image_args(command, volume)

    def process(self):
        """(pid, uid) of the server process inside the container."""
        for pid in descendants(self.proc.pid):
            try:
                with open("/proc/%d/comm" % pid) as f:
                    if f.read().strip() != "jampacker":
                        continue
                with open("/proc/%d/status" % pid) as f:
                    uid = next(int(line.split()[1]) for line in f if line.startswith("Uid:"))
            except OSError:
                continue
            return pid, uid
        raise AssertionError("no jampacker process under buildah run %d" % self.proc.pid)

    def kill(self):
        """SIGKILL to the server too: it dropped the death signal that ties buildah's chroot
        runtime to `buildah run` when it became the image's user, so it would outlive it."""
        if self.alive():
            for pid in descendants(self.proc.pid):
                try:
                    os.kill(pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
        super().kill()

    def stop(self, timeout=30):
        """SIGTERM to the server itself, as `docker stop` does (buildah run would SIGKILL it);
        returns its exit code."""
        os.kill(self.process()[0], signal.SIGTERM)
        return self.proc.wait(timeout)


def server_args(harness_args):
    """The harness's `BINARY serve ...` arguments for the image: its binary on PATH and the
    database in /data."""
    args = ["jampacker"] + list(harness_args[1:])
    return with_option(args, "--db", VOLUME + "/" + os.path.basename(option(args, "--db")))


class ImageTestCase(harness.ServerTestCase):
    """Servers in the image; each test's temp dir is the volume, owned by the image's USER."""

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="jampacker-image-")
        os.chown(self.tmp, *user_ids)
        self.servers = []

    def start_server(self, db_name="jobs.db", fd_limit=None, wait_ready=True, **kwargs):
        args = server_args(harness.Server(os.path.join(self.tmp, db_name), **kwargs).args)
        if fd_limit is not None:
            args = harness.fd_limited(fd_limit, args)
        return self.start(ImageServer(self.tmp, args), wait_ready)

    def start(self, server, wait_ready=True):
        self.servers.append(server)
        return server.start(timeout=60, wait_ready=wait_ready)

    def check_plan(self, order, plan):
        """The image's `jampacker check ORDER PLAN` must accept the plan (exit 0)."""
        for name, doc in (("order.json", order), ("plan.json", plan)):
            with open(os.path.join(self.tmp, name), "w") as f:
                json.dump(doc, f)
        in_image(["jampacker", "check", VOLUME + "/order.json", VOLUME + "/plan.json"], self.tmp)


class ImageSmokeTest(ImageTestCase):

    def image_command(self):
        """The image's CMD on an ephemeral loopback port (other servers may hold 8080)."""
        return with_option(with_option(config["Cmd"], "--port", "0"), "--host", "127.0.0.1")

    def test_config_runs_as_a_user_with_a_volume_and_a_healthcheck(self):
        self.assertNotIn(config["User"], ("", "root", "0"))
        self.assertNotEqual(user_ids[0], 0)
        self.assertIn(VOLUME, config["Volumes"])
        self.assertEqual(config["WorkingDir"], VOLUME)
        self.assertEqual(config["StopSignal"], "SIGTERM")
        self.assertEqual(config["Cmd"][:2], ["jampacker", "serve"])
        self.assertTrue(option(config["Cmd"], "--db").startswith(VOLUME + "/"), config["Cmd"])
        # The healthcheck probes the port the command listens on, which the image exposes.
        port = option(config["Cmd"], "--port")
        self.assertIn(port + "/tcp", config["ExposedPorts"])
        self.assertIn("http://127.0.0.1:%s/healthz" % port, " ".join(config["Healthcheck"]["Test"]))

    def test_post_poll_check_and_restart_keeps_the_jobs(self):
        server = self.start(ImageServer(self.tmp, self.image_command()))
        pid, uid = server.process()
        self.assertEqual(uid, user_ids[0], "the server runs as the image's USER")

        # The HEALTHCHECK's own command, run in the image, against this server's port.
        test = config["Healthcheck"]["Test"]
        self.assertEqual(test[0], "CMD-SHELL", test)
        probe = test[1].replace(":" + option(config["Cmd"], "--port") + "/", ":%d/" % server.port)
        in_image(["/bin/sh", "-c", probe])

        order = small_order("PO-image")
        status, _, job = server.post_order(order)
        self.assertEqual(status, 202, job)
        done = server.wait_finished(job["id"])
        self.assertEqual(done["status"], "succeeded", done)
        validate("Job", done)
        self.assertEqual(done["result"]["stats"]["placed"], 5)
        self.check_plan(order, done["result"])

        # `docker stop`: SIGTERM, a clean exit; the database is on the volume, the USER's.
        self.assertEqual(server.stop(), 0, server.log_tail())
        db = os.path.join(self.tmp, os.path.basename(option(config["Cmd"], "--db")))
        self.assertEqual(os.stat(db).st_uid, user_ids[0])

        # A new container process on the same volume has the job, plan and all, and takes more.
        again = self.start(ImageServer(self.tmp, self.image_command()))
        status, _, kept = again.get_job(job["id"])
        self.assertEqual(status, 200, kept)
        self.assertEqual(kept["status"], "succeeded")
        self.assertEqual(kept["result"], done["result"])
        self.assertEqual([j["id"] for j in again.list_all()], [job["id"]])
        status, _, second = again.post_order(small_order("PO-image-2"))
        self.assertEqual(status, 202, second)
        self.assertEqual(again.wait_finished(second["id"])["status"], "succeeded")
        self.assertEqual(again.stop(), 0, again.log_tail())


class ImageConnectionExhaustionTest(ImageTestCase, test_connections.ConnectionExhaustionTest):
    """tests/e2e/test_connections.py against the server in the image."""


if __name__ == "__main__":
    unittest.main()
