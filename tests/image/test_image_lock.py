"""scripts/image.sh's lock: a second run waits while another holds it, gives up after
JAMPACKER_IMAGE_LOCK_WAIT_S with exit 75 naming the holder, and goes on once it is free.

The test holds a lock file of its own (JAMPACKER_IMAGE_LOCK) as the first run would; nothing is
built (the image named does not exist, so a run that gets past the lock ends at "no image").
image.sh needs root before it reaches the lock, so the test needs it too.
"""

import fcntl
import os
import selectors
import subprocess
import tempfile
import time
import unittest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
IMAGE_SH = os.path.join(ROOT, "scripts", "image.sh")
DEADLINE_S = 600  # deps.sh image may install podman and buildah first


class ImageLockTest(unittest.TestCase):
    def setUp(self):
        if os.geteuid() != 0:
            self.skipTest("scripts/image.sh needs root before it takes its lock")
        self.dir = tempfile.TemporaryDirectory()
        self.lock_path = os.path.join(self.dir.name, "image.lock")
        self.lock = open(self.lock_path, "w")
        fcntl.flock(self.lock, fcntl.LOCK_EX)  # the "first run"
        self.lock.write(f"{os.getpid()}\n")
        self.lock.flush()

    def tearDown(self):
        self.lock.close()
        self.dir.cleanup()

    def start(self, wait_s):
        env = dict(os.environ, JAMPACKER_IMAGE_LOCK=self.lock_path,
                   JAMPACKER_IMAGE_LOCK_WAIT_S=str(wait_s),
                   JAMPACKER_IMAGE="localhost/jampacker-lock-test-none:latest")
        return subprocess.Popen([IMAGE_SH, "test"], env=env, stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True)

    def read_until(self, proc, needle):
        """Lines of proc's output up to the first holding `needle` (fails at the deadline)."""
        lines = []
        sel = selectors.DefaultSelector()
        sel.register(proc.stdout, selectors.EVENT_READ)
        deadline = time.monotonic() + DEADLINE_S
        while time.monotonic() < deadline:
            if not sel.select(timeout=deadline - time.monotonic()):
                continue
            line = proc.stdout.readline()
            if not line:
                break
            lines.append(line)
            if needle in line:
                return lines
        proc.kill()
        self.fail(f"image.sh never printed {needle!r}; it printed:\n{''.join(lines)}")

    def test_second_run_gives_up_naming_the_holder(self):
        proc = self.start(wait_s=1)
        out, _ = proc.communicate(timeout=DEADLINE_S)
        self.assertEqual(proc.returncode, 75, out)
        self.assertIn(f"waiting up to 1 s for the image.sh run that holds {self.lock_path} "
                      f"(pid {os.getpid()})", out)
        self.assertIn("gave up after 1 s", out)

    def test_second_run_goes_on_once_the_lock_is_free(self):
        proc = self.start(wait_s=DEADLINE_S)
        self.read_until(proc, "waiting up to")
        self.assertIsNone(proc.poll(), "image.sh did not wait for the lock")
        fcntl.flock(self.lock, fcntl.LOCK_UN)
        out, _ = proc.communicate(timeout=DEADLINE_S)
        # Past the lock it ends at the missing image (1), or says why the tools cannot run (77).
        self.assertIn(proc.returncode, (1, 77), out)
        if proc.returncode == 1:
            self.assertIn("no image localhost/jampacker-lock-test-none:latest", out)
        with open(self.lock_path) as f:
            self.assertEqual(f.read().strip(), str(proc.pid), "the lock file names its holder")


if __name__ == "__main__":
    unittest.main()
