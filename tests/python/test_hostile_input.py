"""Hostile input to the Python module (doc/robustness.md, "Checksums and hostile input"):
self-referencing and over-deep dicts and lists, a step count past 2**63, FIFOs and folders
as paths. Each is a pmfrag.Error with a message, never a crash or a hang."""

import os
import sys
import tempfile
import unittest

import pmfrag

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_pmfrag import free_plate  # noqa: E402


class SelfReferencingAndDeepInput(unittest.TestCase):
    def assert_refused(self, case, says, **kwargs):
        with self.assertRaises(pmfrag.CaseError) as cm:
            pmfrag.load_case(case, **kwargs)
        self.assertIn(says, str(cm.exception))

    def test_a_dict_that_contains_itself(self):
        case = free_plate()
        case["run"]["again"] = case["run"]
        self.assert_refused(case, "contains itself")
        top = free_plate()
        top["lattice"]["root"] = top
        self.assert_refused(top, "contains itself")

    def test_a_list_that_contains_itself(self):
        case = free_plate()
        loop = []
        loop.append(loop)
        case["phase"][0]["extra"] = loop
        self.assert_refused(case, "contains itself")

    def test_input_nested_1e5_deep(self):
        deep_dict, deep_list = {}, []
        for _ in range(100_000):
            deep_dict, deep_list = {"a": deep_dict}, [deep_list]
        for deep in (deep_dict, deep_list):
            case = free_plate()
            case["run"]["deep"] = deep
            self.assert_refused(case, "nested more than 64")

    def test_overrides_that_contain_themselves(self):
        loop = {}
        loop["run"] = loop
        with self.assertRaises(pmfrag.CaseError):
            pmfrag.load_case(free_plate(), overrides={"run": loop})
        with self.assertRaises(pmfrag.CaseError):
            pmfrag.load_case(free_plate(), overrides=loop)

    def test_shared_but_acyclic_values_are_fine(self):
        shared = [0.0, 0.0]
        case = free_plate()
        case["specimen"]["shape"]["lo"] = shared
        case["group"][0]["region"]["lo"] = [-0.5e-3, -0.5e-3]
        self.assertEqual(pmfrag.load_case(case).name, "free_plate")


class StepCount(unittest.TestCase):
    def test_2_to_the_63_steps_is_refused(self):
        plan = pmfrag.load_case(free_plate()).plan()
        with self.assertRaises(pmfrag.Error) as cm:
            plan.step(2**63)
        self.assertIn("2**63", str(cm.exception))
        self.assertEqual(plan.step(3), 3)  # the plan is unharmed


class NonRegularPaths(unittest.TestCase):
    def test_fifo_and_folder_are_refused_without_blocking(self):
        with tempfile.TemporaryDirectory() as d:
            fifo = os.path.join(d, "pipe.toml")
            os.mkfifo(fifo)
            for path in (fifo, d):
                with self.assertRaises(pmfrag.OutputError) as cm:
                    pmfrag.load_case(path)
                self.assertIn("must be a regular file", str(cm.exception))
                with self.assertRaises(pmfrag.OutputError):
                    pmfrag.open_run(path)


if __name__ == "__main__":
    unittest.main()
