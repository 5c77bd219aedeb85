"""The reduced versions of the shipped cases (cases/manifest.toml), run by
scripts/run_cases.py's own functions, checked for what the physics guarantees:
- every case runs and its energy ledger closes within LEDGER_TOLERANCE of the energy scale;
- a mirror-symmetric specimen under a mirror-symmetric load (the hexagonal drop-weight test,
  the 3-D compression block) breaks mirror-symmetrically without disorder: every break
  midpoint has a mirror image among the breaks within SYMMETRY_TOLERANCE r0;
- nothing breaks below a load bound: the composite pulled for 40 us has a mean strain of
  1.3e-3, three times that at a void's edge (the circular-hole factor) is 4e-3, below the
  weakest bond's critical stretch of 6e-3, so no bond may break;
- a specimen pulled apart ends in at least two fragments (composite extension, copper plate);
- without contacts, particles of the crushed composite pass closer than with the paper's
  second-neighbour contacts.
"""

import importlib.util
import os
import tempfile
import tomllib
import unittest

import numpy as np
from scipy.spatial import cKDTree

import pmfrag

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.environ.get("PMFRAG_SOURCE_DIR", os.path.dirname(os.path.dirname(HERE)))

LEDGER_TOLERANCE = 0.02     # |residual| / energy scale at the end of the run
SYMMETRY_TOLERANCE = 1e-9   # [r0]


def load_runner():
    spec = importlib.util.spec_from_file_location(
        "run_cases", os.path.join(SRC, "scripts", "run_cases.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    module.pmfrag = pmfrag
    return module


class ReducedCases(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.runner = load_runner()
        with open(os.path.join(SRC, "cases", "manifest.toml"), "rb") as f:
            cls.manifest = tomllib.load(f)
        cls.tmp = tempfile.TemporaryDirectory()
        cls.rows = {}
        for entry in cls.manifest["case"]:
            cls.rows[entry["name"]] = cls.runner.run_one(entry, cls.tmp.name, True, 0)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def entry(self, name):
        return next(c for c in self.manifest["case"] if c["name"] == name)

    def test_every_case_runs_and_its_ledger_closes(self):
        self.assertEqual(len(self.rows), len(self.manifest["case"]))
        for name, row in self.rows.items():
            with self.subTest(case=name):
                self.assertGreater(row["particles"], 1000)
                self.assertLess(row["ledger_residual"], LEDGER_TOLERANCE)

    def test_symmetric_specimens_break_symmetrically(self):
        for name in ["drop_weight_hex", "bcc_compression_3d"]:
            with self.subTest(case=name), pmfrag.open_run(
                    os.path.join(self.tmp.name, self.rows[name]["file"])) as run:
                lattice = run.lattice()
                mid = run.breaks()["midpoint"][:, :run.dim]
                self.assertGreater(len(mid), 50)
                centre = 0.5 * (lattice["positions"].min(0) + lattice["positions"].max(0))
                mirrored = mid.copy()
                mirrored[:, 0] = 2 * centre[0] - mirrored[:, 0]
                gap, _ = cKDTree(mid).query(mirrored)
                self.assertLess(gap.max() / lattice["r0"], SYMMETRY_TOLERANCE)

    def test_nothing_breaks_below_the_load_bound(self):
        row = self.runner.run_one(self.entry("composite_extension"), self.tmp.name, False, 0,
                                  {"run.name": "extension_below_bound", "run.end_time": 4.0e-5,
                                   "output.frame_times": [0.0, 4.0e-5]})
        self.assertEqual(row["broken_bonds"], 0)

    def test_a_specimen_pulled_apart_ends_in_pieces(self):
        for name in ["composite_extension", "copper_slit_plate"]:
            with self.subTest(case=name):
                self.assertGreaterEqual(self.rows[name]["fragments"], 2)
                self.assertLess(self.rows[name]["largest_fraction"], 0.999)

    def test_the_summary_renders_as_a_report(self):
        # summary.json of the runner (schema pmfrag-report-1) read by `pmfrag report`: every
        # case pictured, every ledger check passing, every passing curve a figure.
        import json
        import subprocess
        self.runner.write_summary(self.tmp.name, list(self.rows.values()), None, True)
        with open(os.path.join(self.tmp.name, "summary.json")) as f:
            j = json.load(f)
        self.assertEqual(len(j["runs"]), len(self.rows))
        self.assertTrue(all(c["pass"] for c in j["checks"]))
        exe = os.environ.get("PMFRAG_EXE")
        if not exe:
            self.skipTest("PMFRAG_EXE not set")
        r = subprocess.run([exe, "report", self.tmp.name], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr[-2000:])
        html = os.path.join(self.tmp.name, "report", "report.html")
        with open(html) as f:
            page = f.read()
        self.assertGreaterEqual(page.count("<img"), len(self.rows) * 2)  # pictures + curves

    def test_contacts_keep_unbonded_particles_apart(self):
        off = self.rows["interpenetration_off"]["min_unbonded_r0"]
        paper = self.rows["interpenetration_paper"]["min_unbonded_r0"]
        self.assertLess(off, 1.0)  # broken bonds let particles approach below r0
        self.assertGreater(paper, off)


if __name__ == "__main__":
    unittest.main()
