"""Runs examples/sweep_critical_stretch.py and checks its CSV: the columns, the (p, q) pairs, and
physically sensible values (the bridge's peak strain against the analytic one, the ideal
strengths of doc/bridge.md section 11, the measured critical strain and strength of the
virtual tension test against the bridge's prediction)."""

import csv
import os
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.environ.get("PMFRAG_SOURCE_DIR", os.path.dirname(os.path.dirname(HERE)))
SCRIPT = os.path.join(SRC, "examples", "sweep_critical_stretch.py")

# Stated tolerances of the virtual test (affine pull ramped to 1 m/s, c_L = 4564 m/s; the
# measured errors are about 3e-4).
STRAIN_TOLERANCE = 0.005  # relative, measured vs predicted critical strain
STRESS_TOLERANCE = 0.005  # relative, measured vs target strength


class SweepExample(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.csv = os.path.join(cls.tmp.name, "sweep.csv")
        t0 = time.time()
        cls.proc = subprocess.run([sys.executable, SCRIPT, "--out", cls.csv],
                                  capture_output=True, text=True, env=os.environ.copy())
        cls.seconds = time.time() - t0
        if cls.proc.returncode == 0:
            with open(cls.csv, newline="") as f:
                cls.header = next(csv.reader(f))
            with open(cls.csv, newline="") as f:
                cls.rows = list(csv.DictReader(f))
        print(cls.proc.stdout, file=sys.stderr)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def setUp(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)

    def test_columns_and_pairs(self):
        self.assertEqual(self.header, [
            "p", "q", "peak_strain_analytic", "peak_strain_bridge", "ideal_strength_Pa",
            "target_sigma_t_Pa", "critical_stretch", "predicted_strain", "measured_strain",
            "strain_rel_error", "measured_stress_Pa", "stress_rel_error", "first_break_stretch",
            "particles", "steps"])
        self.assertEqual([(int(r["p"]), int(r["q"])) for r in self.rows],
                         [(7, 14), (5, 10), (2, 10), (3, 5)])
        self.assertLess(self.seconds, 60)

    def test_peak_strain_is_analytic(self):
        for r in self.rows:
            p, q = int(r["p"]), int(r["q"])
            analytic = (q / p) ** (1 / (q - p)) - 1
            self.assertAlmostEqual(float(r["peak_strain_analytic"]), analytic, delta=1e-9)
            self.assertAlmostEqual(float(r["peak_strain_bridge"]), analytic, delta=1e-9)

    def test_ideal_strength_as_documented(self):
        # doc/bridge.md section 11: sigma_t / E at E = 50 GPa, break at the peak.
        documented = {(7, 14): 0.0357, (5, 10): 0.0500, (2, 10): 0.0669, (3, 5): 0.0930}
        for r in self.rows:
            pq = (int(r["p"]), int(r["q"]))
            self.assertAlmostEqual(float(r["ideal_strength_Pa"]) / 5e10, documented[pq],
                                   delta=1e-4)

    def test_critical_stretch_sensible(self):
        for r in self.rows:
            s = float(r["critical_stretch"])
            # Below the peak; above sigma_t / E because the bond softens as it stretches.
            self.assertLess(s, float(r["peak_strain_analytic"]))
            self.assertGreater(s, 1e9 / 5e10)
            self.assertLess(s, 1.5 * 1e9 / 5e10)
            # Along a row the strain at the event is the bond's stretch itself.
            self.assertAlmostEqual(float(r["predicted_strain"]), s, delta=1e-9)
            # The first bond broke just past s (one step's stretch increment).
            self.assertGreater(float(r["first_break_stretch"]), s)
            self.assertLess(float(r["first_break_stretch"]), 1.01 * s)
        # The bond force softens as F ~ k x (1 - (p + q + 1) x / 2 + ...): the larger p + q,
        # the more stretch the same stress needs, so s falls from (7,14) to (3,5).
        s = [float(r["critical_stretch"]) for r in self.rows]
        self.assertEqual(s, sorted(s, reverse=True))

    def test_measured_agrees_with_predicted(self):
        for r in self.rows:
            self.assertLess(abs(float(r["strain_rel_error"])), STRAIN_TOLERANCE, r)
            self.assertLess(abs(float(r["stress_rel_error"])), STRESS_TOLERANCE, r)
            self.assertGreater(int(r["steps"]), 100)


if __name__ == "__main__":
    unittest.main()
