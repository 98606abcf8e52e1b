"""Plan pictures against the real server: GET /v1/jobs/{id}/bins/{k}.png and .svg (README
"Pictures"): the PNG has the width asked and ink at every box, ?step=N draws fewer boxes, and
bad input is a problem+json."""

import json
import os
import struct
import time
import unittest
import xml.etree.ElementTree as ET
import zlib

import harness
from harness import small_order
from test_keys import bearer, keys_cli

SVG_NS = "{http://www.w3.org/2000/svg}"
WHITE = (255, 255, 255)


def decode_png(data):
    """(width, height, rows of (r, g, b)) of an 8-bit RGB PNG, with the standard library only
    (the test decodes; the server encodes with OpenCV)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", data[:8]
    pos, idat, width, height = 8, b"", 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        chunk = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", chunk)
            assert (depth, colour, interlace) == (8, 2, 0), (depth, colour, interlace)
        elif kind == b"IDAT":
            idat += chunk
    raw = zlib.decompress(idat)
    stride, bpp, rows, prev = width * 3, 3, [], bytearray(width * 3)
    for y in range(height):
        start = y * (stride + 1)
        kind, line = raw[start], bytearray(raw[start + 1:start + 1 + stride])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[3 * x:3 * x + 3]) for x in range(width)])
        prev = line
    return width, height, rows


def box_groups(svg_bytes):
    """The SVG's box groups: (sequence, the centre of its first polygon, its top face)."""
    root = ET.fromstring(svg_bytes)
    out = []
    for g in root.iter(SVG_NS + "g"):
        if g.get("class") != "box":
            continue
        points = [tuple(map(float, p.split(","))) for p in g.find(SVG_NS + "polygon").get("points").split()]
        centre = (sum(p[0] for p in points) / len(points), sum(p[1] for p in points) / len(points))
        out.append((int(g.get("data-sequence")), centre))
    return root, out


class RenderTest(harness.ServerTestCase):

    def plan_job(self, server):
        order = small_order("PIC-1", quantity=6)
        status, _, job = server.post_order(order, {"Idempotency-Key": "PIC-1"})
        self.assertEqual(status, 202, job)
        done = server.wait_finished(job["id"], timeout=60)
        self.assertEqual(done["status"], "succeeded", harness.brief(done))
        return done

    def test_png_and_svg_of_a_bin(self):
        server = self.start_server()
        job = self.plan_job(server)
        placements = job["result"]["bins"][0]["placements"]
        base = "/v1/jobs/%s/bins/0" % job["id"]

        status, headers, svg = server.request("GET", base + ".svg?width=500")
        self.assertEqual(status, 200, svg[:300])
        self.assertEqual(headers["content-type"], "image/svg+xml")
        root, groups = box_groups(svg)
        self.assertEqual(sorted(s for s, _ in groups), sorted(p["sequence"] for p in placements))
        self.assertEqual(root.get("width"), "500")

        status, headers, png = server.request("GET", base + ".png?width=500")
        self.assertEqual(status, 200, png[:300])
        self.assertEqual(headers["content-type"], "image/png")
        width, height, rows = decode_png(png)
        self.assertEqual((width, height), (500, int(root.get("height"))))
        for sequence, (x, y) in groups:
            self.assertNotEqual(rows[int(y)][int(x)], WHITE, "no ink at box %d" % sequence)
        inked = sum(px != WHITE for row in rows for px in row)

        # The first placement alone: one box, less ink, the same frame.
        status, _, svg1 = server.request("GET", base + ".svg?width=500&step=1")
        self.assertEqual(status, 200)
        self.assertEqual([s for s, _ in box_groups(svg1)[1]], [min(p["sequence"] for p in placements)])
        status, _, png1 = server.request("GET", base + ".png?width=500&step=1")
        self.assertEqual(status, 200)
        w1, h1, rows1 = decode_png(png1)
        self.assertEqual((w1, h1), (width, height))
        self.assertLess(sum(px != WHITE for row in rows1 for px in row), inked)

        # A conditional GET of the same picture.
        status, again_headers, body = server.request("GET", base + ".png?width=500",
                                                     headers={"If-None-Match": headers["etag"]})
        self.assertEqual((status, body), (304, b""))

    def test_refusals_are_problems(self):
        server = self.start_server()
        job = self.plan_job(server)
        bins = len(job["result"]["bins"])
        count = len(job["result"]["bins"][0]["placements"])
        base = "/v1/jobs/%s/bins/" % job["id"]
        cases = [
            (base + "%d.png" % bins, 404, "not-found"),
            ("/v1/jobs/jnope/bins/0.svg", 404, "not-found"),
            (base + "zero.png", 400, "bad-request"),
            (base + "0.png?step=%d" % (count + 1), 400, "bad-request"),
            (base + "0.svg?width=10", 400, "bad-request"),
        ]
        for path, want, slug in cases:
            status, headers, body = server.request("GET", path)
            self.assertEqual(status, want, (path, body))
            self.assertEqual(headers["content-type"], "application/problem+json", path)
            self.assertEqual(json.loads(body)["type"], "urn:jampacker:problem:" + slug, path)

    def test_pictures_are_scoped_to_the_owner(self):
        """With keys, another tenant's job is the same 404 as an unknown one; the owner and an
        admin get the picture."""
        db = os.path.join(self.tmp, "jobs.db")
        keys = {}
        for name, scope in (("tenant-a", "orders"), ("tenant-b", "orders"), ("ops", "admin")):
            code, out, err = keys_cli(db, "create", "--name", name, "--scope", scope)
            self.assertEqual(code, 0, err)
            keys[name] = out.strip()
        server = self.start_server(extra=("--require-keys",))
        status, _, job = server.post_order(small_order("PIC-A"),
                                           dict(bearer(keys["tenant-a"]), **{"Prefer": "wait=30"}))
        self.assertIn(status, (200, 202), job)
        path = "/v1/jobs/%s/bins/0.svg" % job["id"]
        self.assertEqual(server.request("GET", path)[0], 401)
        status, _, other = server.request("GET", path, headers=bearer(keys["tenant-b"]))
        _, _, unknown = server.request("GET", "/v1/jobs/j%s/bins/0.svg" % ("0" * 32),
                                       headers=bearer(keys["tenant-b"]))
        self.assertEqual(status, 404)
        self.assertEqual(json.loads(other)["type"], json.loads(unknown)["type"])
        for owner in ("tenant-a", "ops"):
            status, _, body = self.wait_picture(server, path, keys[owner])
            self.assertEqual(status, 200, (owner, body[:300]))

    def wait_picture(self, server, path, key, timeout=60):
        """The picture once the job has a plan (409 until then), within `timeout` s."""
        deadline = time.monotonic() + timeout
        while True:
            status, headers, body = server.request("GET", path, headers=bearer(key))
            if status != 409 or time.monotonic() > deadline:
                return status, headers, body
            time.sleep(0.05)


if __name__ == "__main__":
    unittest.main()
