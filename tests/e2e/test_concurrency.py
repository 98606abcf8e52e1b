"""200 orders posted at once from many threads all complete, and every response body matches
openapi.yaml's schemas."""

import concurrent.futures
import json
import unittest

import harness
from harness import random_order, validate

ORDERS = 200


class ConcurrencyTest(harness.ServerTestCase):

    def test_200_concurrent_orders_complete_and_match_the_schemas(self):
        server = self.start_server(workers=2)
        orders = [random_order("PO-conc-%03d" % i, units=12, seed=i, lines=4) for i in range(ORDERS)]

        def post(order):
            return server.post_order(order, headers={"X-Request-Id": order["order_id"]})

        with concurrent.futures.ThreadPoolExecutor(max_workers=32) as pool:
            answers = list(pool.map(post, orders))
        ids = []
        for order, (status, headers, job) in zip(orders, answers):
            self.assertEqual(status, 202, job)
            validate("Job", job)
            self.assertEqual(job["order_id"], order["order_id"])
            self.assertEqual(headers.get("x-request-id"), order["order_id"])
            ids.append(job["id"])
        self.assertEqual(len(set(ids)), ORDERS, "ids are unique")

        def finish(job_id):
            return server.wait_finished(job_id, timeout=120, interval=0.2)

        with concurrent.futures.ThreadPoolExecutor(max_workers=8) as pool:
            finished = list(pool.map(finish, ids))
        for order, job in zip(orders, finished):
            self.assertEqual(job["status"], "succeeded", job)
            validate("Job", job)
            validate("Plan", job["result"])
            self.assertEqual(job["result"]["order_id"], order["order_id"])
        for order, job in zip(orders, finished):
            self.check_plan(order, job["result"])

        pages = 0
        token = None
        listed = []
        while True:
            path = "/v1/jobs?limit=100" + ("&page_token=" + token if token else "")
            status, _, page = server.json_request("GET", path)
            self.assertEqual(status, 200)
            validate("JobPage", page)
            listed.extend(j["id"] for j in page["jobs"])
            pages += 1
            token = page["next_page_token"]
            if token is None:
                break
        self.assertEqual(sorted(listed), sorted(ids))
        self.assertEqual(pages, 2)

        # Problems match the Problem schema too.
        status, _, problem = server.json_request("GET", "/v1/jobs/" + "j" + "0" * 24)
        self.assertEqual(status, 404)
        validate("Problem", problem)
        status, _, problem = server.request("POST", "/v1/orders", json.dumps({"items": 1}))
        validate("Problem", json.loads(problem))


if __name__ == "__main__":
    unittest.main()
