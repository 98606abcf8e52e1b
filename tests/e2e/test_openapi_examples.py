"""openapi.yaml's examples match its own schemas (so the schemas the e2e tests validate against
are themselves checked), and every route of docs/http-contract.md is described."""

import re
import unittest

import harness
from harness import openapi_spec, validate

EXAMPLE_SCHEMAS = {
    "SmallOrder": "Order", "QueuedJob": "Job", "RunningJob": "Job", "CanceledJob": "Job",
    "SucceededJob": "Job", "JobPage": "JobPage", "MalformedJsonProblem": "Problem",
    "ValidationProblem": "Problem", "IdempotencyKeyReuseProblem": "Problem",
    "BadLimitProblem": "Problem", "NotFoundProblem": "Problem", "NotCancelableProblem": "Problem",
    "NotDeletableProblem": "Problem", "MalformedXmlProblem": "Problem", "NoPlanProblem": "Problem",
    "SessionCatalogue": "Order",
}


class OpenApiExamplesTest(unittest.TestCase):

    def test_component_examples_match_their_schemas(self):
        examples = openapi_spec()["components"]["examples"]
        self.assertEqual(set(examples), set(EXAMPLE_SCHEMAS))
        for name, schema in EXAMPLE_SCHEMAS.items():
            with self.subTest(name):
                validate(schema, examples[name]["value"])

    def test_schema_examples_match_their_schemas(self):
        for name, schema in openapi_spec()["components"]["schemas"].items():
            for example in schema.get("examples", []):
                with self.subTest(name):
                    validate(name, example)

    def test_schemas_reject_what_the_server_rejects(self):
        bad_orders = [
            {"bin": {"size": [1, 2]}, "items": [{"sku": "A", "size": [1, 1, 1]}]},
            {"bin": {"size": [1, 2, 0]}, "items": [{"sku": "A", "size": [1, 1, 1]}]},
            {"bin": {"size": [1, 2, 3]}, "items": []},
            {"bin": {"size": [1, 2, 3]}, "items": [{"sku": "A", "size": [1, 1, 1], "quantity": 0}]},
            {"bin": {"size": [1, 2, 3]}, "items": [{"sku": "A", "size": [1, 1, 1e7]}]},
            {"bin": {"size": [1, 2, 3]}, "items": [{"sku": "A", "size": [1, 1, 1], "rotation": "x"}]},
            {"bin": {"size": [1, 2, 3]}, "items": [{"sku": "A", "size": [1, 1, 1]}], "planner": "x"},
            {"bin": {"size": [1, 2, 3]}, "items": [{"sku": "A", "size": [1, 1, 1]}],
             "options": {"min_support": 2}},
        ]
        for order in bad_orders:
            with self.subTest(order=order):
                with self.assertRaises(AssertionError):
                    validate("Order", order)

    def test_every_contract_route_is_described(self):
        with open(harness.SOURCE_DIR + "/docs/http-contract.md") as f:
            contract = f.read()
        routes = set(re.findall(r"^\| `(GET|POST|DELETE|PUT|PATCH) ([^ `?]+)", contract, re.M))
        self.assertGreaterEqual(len(routes), 10)
        paths = openapi_spec()["paths"]
        for method, path in routes:
            with self.subTest(route="%s %s" % (method, path)):
                self.assertIn(path, paths)
                self.assertIn(method.lower(), paths[path])


if __name__ == "__main__":
    unittest.main()
