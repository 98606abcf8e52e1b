"""VMAC XML over HTTP against the real server: POST /v1/orders with an order.xml, then
GET /v1/jobs/{id}/packlist.xml (README "Pack with curl"; docs/http-contract.md)."""

import json
import os
import unittest
import xml.etree.ElementTree as ET

import harness
from harness import small_order, validate

CHALLENGE2 = os.path.join(harness.SOURCE_DIR, "tests", "data", "vmac", "Challenge2.order.xml")
XML = {"Content-Type": "application/xml"}


def read_challenge2():
    with open(CHALLENGE2, "rb") as f:
        return f.read()


def packages_of(packlist_bytes):
    """The Package elements of every PackPallet, per pallet, from a pack list's bytes."""
    root = ET.fromstring(packlist_bytes)
    pallets = root.findall("./PackList/PackPallets/PackPallet")
    return [pallet.findall("./Packages/Package") for pallet in pallets]


class VmacTest(harness.ServerTestCase):

    def post_xml(self, server, body, headers=None):
        return server.json_request("POST", "/v1/orders", body, dict(XML, **(headers or {})))

    def test_challenge2_order_xml_to_packlist_xml(self):
        server = self.start_server()
        status, headers, job = self.post_xml(server, read_challenge2())
        self.assertEqual(status, 202, job)
        validate("Job", job)
        self.assertEqual(job["progress"]["total"], 124)
        self.assertEqual(headers["location"], "/v1/jobs/" + job["id"])
        # A pack list exists only once the job has succeeded.
        packlist = "/v1/jobs/%s/packlist.xml" % job["id"]
        # (Or, on a fast machine, the pack list itself: the job may already have succeeded.)
        status, headers, body = server.request("GET", packlist)
        if status == 409:  # still queued or running: the documented answer
            self.assertEqual(headers["content-type"], "application/problem+json")
            self.assertEqual(json.loads(body)["type"], "urn:jampacker:problem:no-plan")
        else:
            self.assertEqual(status, 200, body[:500])

        done = server.wait_finished(job["id"], timeout=120)
        self.assertEqual(done["status"], "succeeded", harness.brief(done))
        self.assertEqual(done["result"]["stats"]["units"], 124)

        status, headers, body = server.request("GET", "/v1/jobs/%s/packlist.xml" % job["id"])
        self.assertEqual(status, 200, body[:500])
        self.assertTrue(headers["content-type"].startswith("application/xml"), headers)
        pallets = packages_of(body)
        self.assertGreaterEqual(len(pallets), 1)
        self.assertEqual(done["result"]["stats"]["placed"], 124, "every box fits the pallet")
        self.assertEqual(len(pallets), len(done["result"]["bins"]))  # one PackPallet per bin
        self.assertEqual(sum(len(p) for p in pallets), 124)
        for packages in pallets:
            sequence = [int(p.findtext("PackSequence")) for p in packages]
            self.assertEqual(sorted(sequence), list(range(1, len(packages) + 1)), sequence)
        # Every ordered barcode appears once.
        ordered = {b.text for b in ET.fromstring(read_challenge2()).iter("Barcode")}
        packed = [p.findtext("Barcode") for packages in pallets for p in packages]
        self.assertEqual(len(ordered), 124)
        self.assertEqual(sorted(packed), sorted(ordered))

        # HEAD is GET without the body; the same order again is the same stored document.
        status, headers, body = server.request("HEAD", "/v1/jobs/%s/packlist.xml" % job["id"])
        self.assertEqual((status, body), (200, b""))
        key = {"Idempotency-Key": "vmac-challenge2"}
        first = self.post_xml(server, read_challenge2(), key)
        again = self.post_xml(server, read_challenge2(), key)
        self.assertIn(first[0], (200, 202), first[2])
        self.assertEqual(again[1].get("idempotency-replayed"), "true")
        self.assertEqual(again[2]["id"], first[2]["id"])

    def test_json_order_gets_a_packlist_too(self):
        server = self.start_server()
        status, _, job = server.post_order(small_order("PO-json-packlist"),
                                           headers={"Prefer": "wait=30"})
        self.assertEqual(status, 200, job)
        self.assertEqual(job["status"], "succeeded")
        status, headers, body = server.request("GET", "/v1/jobs/%s/packlist.xml" % job["id"])
        self.assertEqual(status, 200, body[:500])
        self.assertTrue(headers["content-type"].startswith("application/xml"), headers)
        packages = [p for pallet in packages_of(body) for p in pallet]
        self.assertEqual(len(packages), job["result"]["stats"]["placed"])
        barcodes = [p.findtext("Barcode") for p in packages]
        self.assertTrue(all(barcodes), "generated barcodes for items without VMAC fields")
        self.assertEqual(len(set(barcodes)), len(barcodes))

    def test_packlist_errors(self):
        server = self.start_server()
        status, headers, problem = server.json_request("GET", "/v1/jobs/jnope/packlist.xml")
        self.assertEqual(status, 404, problem)
        self.assertEqual(headers["content-type"], "application/problem+json")
        self.assertEqual(problem["type"], "urn:jampacker:problem:not-found")
        validate("Problem", problem)

    def test_not_well_formed_xml_is_400(self):
        server = self.start_server()
        status, headers, problem = self.post_xml(server, b"<Message><PalletInit></Message>")
        self.assertEqual(status, 400, problem)
        self.assertEqual(headers["content-type"], "application/problem+json")
        self.assertEqual(problem["type"], "urn:jampacker:problem:malformed-xml")
        validate("Problem", problem)
        # text/xml is the same media type for this purpose.
        status, _, problem = server.json_request("POST", "/v1/orders", b"not xml at all",
                                                 {"Content-Type": "text/xml"})
        self.assertEqual(status, 400, problem)

    def test_invalid_element_is_422_naming_it(self):
        server = self.start_server()
        text = read_challenge2().decode()
        # The first article's length becomes negative.
        bad = text.replace("<Length>132</Length>", "<Length>-132</Length>", 1)
        self.assertNotEqual(bad, text)
        status, headers, problem = self.post_xml(server, bad.encode())
        self.assertEqual(status, 422, problem)
        self.assertEqual(headers["content-type"], "application/problem+json")
        self.assertEqual(problem["type"], "urn:jampacker:problem:validation")
        validate("Problem", problem)
        pointers = [e["pointer"] for e in problem["errors"]]
        self.assertTrue(any(p.startswith("/Message/Order/OrderLines/OrderLine") and
                            p.endswith("/Article/Length") for p in pointers), problem)

    def test_other_content_types_are_still_415(self):
        server = self.start_server()
        status, _, problem = server.json_request("POST", "/v1/orders", read_challenge2(),
                                                 {"Content-Type": "text/plain"})
        self.assertEqual(status, 415, problem)
        self.assertEqual(problem["type"], "urn:jampacker:problem:unsupported-media-type")


if __name__ == "__main__":
    unittest.main()
