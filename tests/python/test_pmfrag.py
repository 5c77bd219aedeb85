"""Tests of the Python module (run by ctest: PYTHONPATH=build/.../python /usr/bin/python3).

Physics checks, not only "it runs": positions at step 0 are the hexagonal lattice, momentum
is conserved by the free plate, the energy ledger balances, dt scales as 1/sqrt(k) under an
override, counts equal `pmfrag check`'s, a run file reads back bitwise what the plan holds, the
bridge's inverse -> forward round trip returns E and sigma_t, and every error type arrives as
its Python exception with the library's message.
"""

import math
import os
import re
import subprocess
import sys
import threading
import time
import tempfile
import tomllib
import unittest

import numpy as np

import pmfrag

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.environ.get("PMFRAG_SOURCE_DIR", os.path.dirname(os.path.dirname(HERE)))
EXE = os.environ.get("PMFRAG_EXE", "")
SMALL_PULL = os.path.join(SRC, "tests", "data", "cases", "small_pull.toml")
R0 = 0.002
ROW = math.sqrt(3) / 2 * R0


def free_plate(nx=12, ny=8, velocity=(5.0, -2.0), name="free_plate", brk="peak"):
    """A hex plate with no boundary condition; the left column starts moving."""
    return {
        "run": {"name": name, "end_time": 1e-6},
        "lattice": {"kind": "hex2d", "r0": R0, "thickness": R0},
        "phase": [{"name": "rock", "density": 2700.0}],
        "bond": [{"phases": ["rock", "rock"], "p": 7, "q": 14, "k": 8.66e7, "break": brk}],
        "specimen": {
            "phase": "rock",
            "shape": {"type": "rectangle", "lo": [0.0, 0.0], "hi": [(nx - 1) * R0, (ny - 1) * ROW]},
        },
        "group": [
            {"name": "left", "region": {"type": "rectangle", "lo": [-0.25 * R0, -0.25 * R0],
                                        "hi": [0.25 * R0, ny * ROW]}},
        ],
        "initial_velocity": [{"group": "left", "vx": velocity[0], "vy": velocity[1]}],
    }


def hex_sites(nx, ny):
    """The sites pm's hex2d lattice puts in the rectangle [0, (nx-1) r0] x [0, (ny-1) row]."""
    pts = []
    for j in range(ny):
        shift = 0.5 * R0 if j % 2 else 0.0
        i = 0
        while i * R0 + shift <= (nx - 1) * R0 * (1 + 1e-12):
            pts.append((i * R0 + shift, j * ROW))
            i += 1
    return np.array(pts)


def sorted_rows(a):
    return a[np.lexsort(a.T[::-1])]


class LoadCase(unittest.TestCase):
    def test_from_file(self):
        case = pmfrag.load_case(SMALL_PULL)
        self.assertEqual(case.name, "small_pull")
        self.assertEqual(case.end_time, 2.0e-5)
        self.assertEqual(case.lattice, "hex2d")
        self.assertEqual(case.dim, 2)
        self.assertEqual(case.r0, R0)
        self.assertIn("[run]", case.resolved_toml)
        self.assertIn("end_time", case.resolved_toml)
        self.assertEqual(case.time_step["safety"], 0.5)

    def test_from_dict_equals_file(self):
        from_file = pmfrag.load_case(SMALL_PULL)
        from_dict = pmfrag.load_case(from_file.to_dict())
        a, b = from_file.plan(), from_dict.plan()
        self.assertEqual(a.counts, b.counts)
        self.assertEqual(a.dt, b.dt)
        np.testing.assert_array_equal(a.positions(), b.positions())

    def test_from_text(self):
        with open(SMALL_PULL) as f:
            text = f.read()
        case = pmfrag.load_case_text(text, path="pull.toml")
        self.assertEqual(case.name, "small_pull")
        self.assertEqual(case.path, "pull.toml")

    def test_dict_with_numpy_values(self):
        d = free_plate()
        d["specimen"]["shape"]["hi"] = np.array(d["specimen"]["shape"]["hi"])
        d["bond"][0]["k"] = np.float64(8.66e7)
        d["bond"][0]["p"] = np.int64(7)
        plan = pmfrag.load_case(d).plan()
        self.assertEqual(plan.counts["particles"], len(hex_sites(12, 8)))

    def test_dotted_overrides(self):
        base = pmfrag.load_case(SMALL_PULL).plan()
        case = pmfrag.load_case(SMALL_PULL, overrides={"run.end_time": 1e-5, "bond[0].k": 1e8})
        self.assertEqual(case.end_time, 1e-5)
        plan = case.plan()
        # The stable bound is 2/omega_max with omega_max^2 ~ k/m: dt scales as 1/sqrt(k).
        self.assertAlmostEqual(plan.dt / base.dt, math.sqrt(8.66e7 / 1e8), delta=1e-12)
        self.assertEqual(plan.steps, math.ceil(1e-5 / plan.dt - 1e-9))
        self.assertIn("k = 100000000", plan.resolved_toml.replace(".0", ""))

    def test_nested_overrides_merge(self):
        case = pmfrag.load_case(SMALL_PULL, overrides={"run": {"end_time": 1e-5}})
        self.assertEqual(case.end_time, 1e-5)
        self.assertEqual(case.name, "small_pull")  # merged into [run], not replaced
        # None removes a key: the default frame interval end_time / 10 applies.
        plan = pmfrag.load_case(SMALL_PULL, overrides={"output.frame_interval": None}).plan()
        self.assertEqual(len(plan.frame_times), 11)
        self.assertAlmostEqual(plan.frame_times[1], 2e-6, delta=1e-18)

    def test_unknown_key_suggests(self):
        with self.assertRaises(pmfrag.CaseError) as e:
            pmfrag.load_case(SMALL_PULL, overrides={"run.end_tme": 1e-5})
        self.assertIn("end_tme", str(e.exception))
        self.assertIn("did you mean 'end_time'", str(e.exception))
        d = free_plate()
        d["bond"][0]["remov"] = 1
        with self.assertRaises(pmfrag.CaseError) as e:
            pmfrag.load_case(d)
        self.assertIn("remov", str(e.exception))

    def test_bad_override_path(self):
        with self.assertRaises(pmfrag.CaseError) as e:
            pmfrag.load_case(SMALL_PULL, overrides={"bond[3].k": 1e8})
        self.assertIn("bond[3]", str(e.exception))
        self.assertIn("1 element", str(e.exception))
        with self.assertRaises(pmfrag.CaseError):
            pmfrag.load_case(SMALL_PULL, overrides={"run.name": None, "run.end_time": [1, None]})

    def test_file_errors_carry_location(self):
        with self.assertRaises(pmfrag.CaseError) as e:
            pmfrag.load_case_text("[run]\nend_time = 1e-5\n[lattice]\nkind = 'hex2d'\nr0 = -1\n",
                                  path="x.toml")
        # Every independent problem, each with its location (here r0 and the missing tables).
        self.assertRegex(str(e.exception), r"(?m)^x\.toml:5:\d+: \[lattice\] r0")
        self.assertRegex(str(e.exception), r"(?m)^x\.toml:\d+:\d+: .*missing required key 'phase'")
        # A group that selects nothing: make_run_plan names the file and line.
        with open(SMALL_PULL) as f:
            text = f.read().replace("lo = [-0.001, -0.001], hi = [0.001, 0.021]",
                                    "lo = [1.0, 1.0], hi = [1.1, 1.1]")
        case = pmfrag.load_case_text(text, path="pull.toml")
        with self.assertRaises(pmfrag.CaseError) as e:
            case.plan()
        self.assertRegex(str(e.exception), r"pull\.toml:\d+:\d+: \[\[group\]\] 'left' selects no")


class PlanInspection(unittest.TestCase):
    def test_counts_equal_check(self):
        if not EXE:
            self.skipTest("PMFRAG_EXE not set")
        out = subprocess.run([EXE, "check", SMALL_PULL], capture_output=True, text=True,
                             check=True).stderr
        plan = pmfrag.load_case(SMALL_PULL).plan()
        c = plan.counts
        m = re.search(r"lattice hex2d, (\d+) particles, (\d+) bonds", out)
        self.assertEqual((int(m.group(1)), int(m.group(2))), (c["particles"], c["bonds"]))

        def listed(label):
            line = re.search(label + r":(.*)", out).group(1).split()
            return {line[k]: int(line[k + 1]) for k in range(0, len(line), 2)}

        self.assertEqual(listed("particles per phase"), c["particles_per_phase"])
        self.assertEqual(listed("bonds per type"), c["bonds_per_type"])
        self.assertEqual(listed("particles per group"), c["particles_per_group"])
        m = re.search(r"time step dt = (\S+) s; stable bound 2/omega_max = (\S+) s", out)
        self.assertAlmostEqual(float(m.group(1)) / plan.dt, 1, delta=1e-3)
        self.assertAlmostEqual(float(m.group(2)) / plan.stable_bound, 1, delta=1e-3)
        self.assertIn(plan.summary().splitlines()[1], out)

    def test_dt_bound_margin(self):
        plan = pmfrag.load_case(SMALL_PULL).plan()
        self.assertAlmostEqual(plan.margin, 2.0, delta=1e-12)  # safety 0.5
        self.assertAlmostEqual(plan.dt * plan.margin, plan.stable_bound, delta=1e-20)
        self.assertEqual(plan.steps, math.ceil(2e-5 / plan.dt - 1e-9))
        self.assertGreater(plan.memory_bytes, plan.n * 2 * 3 * 8)
        self.assertEqual(plan.warnings, [])
        self.assertEqual(plan.probe_names, ["support", "middle"])
        self.assertEqual(plan.series_rows, 21)

    def test_positions_at_step_zero_are_the_lattice(self):
        plan = pmfrag.load_case(free_plate()).plan()
        x = plan.positions()
        self.assertEqual(x.shape, (plan.n, 2))
        self.assertEqual(x.dtype, np.float64)
        expected = hex_sites(12, 8)
        self.assertEqual(len(x), len(expected))
        np.testing.assert_allclose(sorted_rows(x), sorted_rows(expected), rtol=0, atol=1e-15)
        # Bonds are at rest: no force, no damage, every interior particle has 6 bonds.
        self.assertLess(np.abs(plan.forces()).max(), 1e-6 * 8.66e7 * R0 * 1e-6)
        np.testing.assert_array_equal(plan.damage(), np.zeros(plan.n))
        bonds = plan.intact_bonds()
        self.assertEqual(bonds.shape, (plan.counts["bonds"], 3))
        self.assertTrue(np.all(bonds[:, 0] < bonds[:, 1]))
        lengths = np.linalg.norm(x[bonds[:, 0]] - x[bonds[:, 1]], axis=1)
        np.testing.assert_allclose(lengths, R0, rtol=1e-12)
        # The arrays are copies: writing to them does not touch the simulation.
        x[:] = 0
        self.assertGreater(np.abs(plan.positions()).max(), 0)

    def test_masses_and_groups(self):
        plan = pmfrag.load_case(free_plate()).plan()
        m = plan.masses()
        np.testing.assert_allclose(m, 2700 * math.sqrt(3) / 2 * R0 * R0 * R0, rtol=1e-12)
        left = plan.groups()["left"]
        self.assertEqual(len(left), 4)  # x = 0 on the 4 even rows
        np.testing.assert_allclose(plan.positions()[left, 0], 0.0, atol=1e-15)


def random_plate(seed=7, velocity=(5.0, -2.0)):
    """free_plate's material on a random network (random2d) in a 30 r0 x 20 r0 rectangle."""
    d = free_plate(velocity=velocity)
    d["lattice"] = {"kind": "random2d", "r0": R0, "thickness": R0, "seed": seed}
    d["specimen"]["shape"]["hi"] = [30 * R0, 20 * R0]
    d["group"][0]["region"]["hi"] = [1.5 * R0, 20 * R0]
    d["group"][0]["region"]["lo"] = [-R0, -R0]
    return d


class RandomNetwork(unittest.TestCase):
    def test_masses_tile_the_specimen_and_bonds_start_at_rest(self):
        plan = pmfrag.load_case(random_plate()).plan()
        m = plan.masses()
        # Voronoi masses: each its own, all together rho t A.
        self.assertGreater(m.max() / m.min(), 1.2)
        self.assertAlmostEqual(m.sum() / (2700 * R0 * 30 * R0 * 20 * R0), 1.0, delta=1e-12)
        e = plan.energy()
        self.assertLess(e["bond"], 1e-20)  # every bond at its own rest length

    def test_same_seed_same_network_and_threads_agree(self):
        a = pmfrag.load_case(random_plate(seed=7)).plan()
        b = pmfrag.load_case(random_plate(seed=8)).plan()
        self.assertNotEqual(a.positions().shape, (0, 2))
        self.assertFalse(a.positions().shape == b.positions().shape and
                         np.array_equal(a.positions(), b.positions()))
        results = []
        for n in (1, 2):
            pmfrag.set_threads(n)
            plan = pmfrag.load_case(random_plate(seed=7)).plan()
            m = plan.masses()[:, None]
            p0 = (m * plan.velocities()).sum(axis=0)
            plan.step(300)
            p = (m * plan.velocities()).sum(axis=0)
            np.testing.assert_allclose(p, p0, rtol=0, atol=1e-12 * np.abs(p0).max())
            results.append(plan.positions())
        np.testing.assert_array_equal(results[0], results[1])


class Stepping(unittest.TestCase):
    def test_momentum_and_energy_balance(self):
        plan = pmfrag.load_case(free_plate(velocity=(5.0, -2.0))).plan()
        m = plan.masses()[:, None]
        p0 = (m * plan.velocities()).sum(axis=0)
        np.testing.assert_allclose(p0, 4 * m[0, 0] * np.array([5.0, -2.0]), rtol=1e-14)
        e0 = plan.energy()
        self.assertAlmostEqual(e0["kinetic"], 0.5 * 4 * m[0, 0] * 29.0, delta=1e-12 * e0["kinetic"])
        taken = plan.step(400)
        self.assertEqual(taken, 400)
        self.assertEqual(plan.current_step, 400)
        self.assertAlmostEqual(plan.time, 400 * plan.dt, delta=1e-9 * plan.time)
        p = (m * plan.velocities()).sum(axis=0)
        # Pairwise bond forces: momentum is conserved to round-off.
        np.testing.assert_allclose(p, p0, rtol=0, atol=1e-12 * np.abs(p0).max())
        e = plan.energy()
        self.assertGreater(e["bond"], 0.01 * e0["kinetic"])  # energy moved into the bonds
        self.assertLess(abs(e["residual"]) / e["scale"], 3e-3)
        self.assertAlmostEqual(e["kinetic"] + e["bond"], e0["kinetic"], delta=3e-3 * e0["kinetic"])
        # The centre of mass moves uniformly.
        x0 = hex_sites(12, 8)
        com = (m * plan.positions()).sum(axis=0) / m.sum()
        np.testing.assert_allclose(com - x0.mean(axis=0), p0 / m.sum() * plan.time, rtol=1e-9)

    def test_energy_residual_is_second_order(self):
        # Velocity Verlet: the ledger's residual at a fixed time scales as dt^2.
        residual = []
        for safety, n in ((0.5, 400), (0.25, 800)):
            d = free_plate()
            d["time_step"] = {"safety": safety}
            plan = pmfrag.load_case(d).plan()
            plan.step(n)
            e = plan.energy()
            residual.append(abs(e["residual"]) / e["scale"])
        self.assertGreater(residual[0] / residual[1], 3.5)
        self.assertLess(residual[0] / residual[1], 4.5)

    def test_callback_every(self):
        plan = pmfrag.load_case(free_plate()).plan()
        seen = []
        taken = plan.step(100, callback=lambda p: seen.append(p.current_step), every=10)
        self.assertEqual(taken, 100)
        self.assertEqual(seen, list(range(10, 101, 10)))
        # Numbers are absolute: from step 100, every 7 -> 105, 112, ..., 147.
        seen.clear()
        plan.step(50, callback=lambda p: seen.append(p.current_step), every=7)
        self.assertEqual(seen, list(range(105, 151, 7)))
        # Returning False stops.
        calls = []

        def stop_third(p):
            calls.append(p.current_step)
            return len(calls) < 3

        self.assertEqual(plan.step(100, callback=stop_third, every=5), 15)
        self.assertEqual(plan.current_step, 165)

    def test_step_releases_the_gil(self):
        plan = pmfrag.load_case(free_plate(nx=60, ny=40)).plan()
        t0 = time.perf_counter()
        plan.step(200)
        per_step = (time.perf_counter() - t0) / 200
        n = max(200, int(0.4 / per_step))  # about 0.4 s of stepping
        stamps = []
        worker = threading.Thread(target=plan.step, args=(n,))
        t0 = time.perf_counter()
        worker.start()
        while worker.is_alive():
            stamps.append(time.perf_counter())
            time.sleep(0.001)
        duration = time.perf_counter() - t0
        gaps = np.diff([t0] + stamps)
        # With the GIL held the main thread would stall for the whole step loop.
        self.assertGreater(len(stamps), 10)
        self.assertLess(gaps.max(), 0.5 * duration)
        self.assertEqual(plan.current_step, 200 + n)

    def test_three_dimensional(self):
        plan = pmfrag.load_case(os.path.join(SRC, "tests", "data", "cases", "small_bcc.toml")).plan()
        self.assertEqual(plan.dim, 3)
        self.assertEqual(plan.positions().shape, (plan.n, 3))
        self.assertGreater(plan.contact_stiffness, 0)  # dynamic contacts enter the bound
        plan.step(20)
        self.assertEqual(plan.probe_forces()["y_high_face"].shape, (3,))
        # The faces move apart at 200 m/s each.
        v = plan.velocities()
        np.testing.assert_allclose(v[plan.groups()["y_high"], 1], 200.0, rtol=1e-12)

    def test_callback_exception_propagates(self):
        plan = pmfrag.load_case(free_plate()).plan()

        def boom(p):
            raise KeyError("from the callback")

        with self.assertRaises(KeyError):
            plan.step(10, callback=boom, every=2)
        self.assertEqual(plan.current_step, 2)

    def test_threads_give_identical_results(self):
        results = []
        for n in (1, 2):
            pmfrag.set_threads(n)
            self.assertEqual(pmfrag.threads(), n)
            plan = pmfrag.load_case(free_plate(nx=40, ny=30)).plan()
            plan.step(50)
            results.append(plan.positions())
        np.testing.assert_array_equal(results[0], results[1])

    def test_break_events_and_damage(self):
        d = free_plate(velocity=(-1000.0, 0.0))  # the left column is torn off
        plan = pmfrag.load_case(d).plan()
        plan.step(100)
        ev = plan.take_break_events()
        k = len(ev["time"])
        self.assertGreater(k, 0)
        self.assertEqual(k, plan.broken_bonds)
        self.assertEqual(ev["midpoint"].shape, (k, 3))
        self.assertEqual(ev["i"].dtype, np.uint32)
        self.assertTrue(np.all(ev["i"] < ev["j"]))
        # Peak rule: a (7, 14) bond breaks just past r_m / r0 = 2^(1/7).
        peak = 2.0 ** (1.0 / 7.0)
        self.assertTrue(np.all(ev["stretch"] > peak))
        self.assertTrue(np.all(ev["stretch"] < peak + 0.05))
        self.assertTrue(np.all(ev["energy"] > 0))
        np.testing.assert_allclose(ev["time"], ev["step"] * plan.dt, rtol=1e-9)
        self.assertEqual(len(plan.take_break_events()["time"]), 0)  # taken
        # Damage: 1 - intact / initial bonds, consistent with the events.
        dmg = plan.damage()
        self.assertTrue(np.all(dmg[ev["i"]] > 0))
        self.assertEqual(len(plan.intact_bonds()), plan.counts["bonds"] - k)
        initial = np.bincount(plan.intact_bonds()[:, :2].ravel(), minlength=plan.n)
        broken = np.bincount(np.concatenate([ev["i"], ev["j"]]), minlength=plan.n)
        np.testing.assert_allclose(dmg, broken / (initial + broken), rtol=1e-12)

    def test_probe_is_resultant_over_group(self):
        plan = pmfrag.load_case(SMALL_PULL).plan()
        plan.step(200)
        f = plan.forces()
        left = plan.groups()["left"]
        probes = plan.probe_forces()
        np.testing.assert_allclose(probes["support"], f[left].sum(axis=0), rtol=1e-12)
        self.assertEqual(probes["middle"].shape, (2,))
        self.assertGreater(probes["support"][0], 0)  # the pulled strip drags the support along +x


class RunFiles(unittest.TestCase):
    def test_run_and_read_back(self):
        with tempfile.TemporaryDirectory() as tmp:
            plan_case = pmfrag.load_case(SMALL_PULL, overrides={"run.end_time": 4e-6,
                                                                "output.frame_interval": 1e-6,
                                                                "output.series_interval": 5e-7})
            plan = plan_case.plan()
            calls = []
            s = plan.run(out_dir=tmp, callback=lambda p: calls.append(p.current_step), every=25)
            self.assertEqual(s["steps"], plan.steps)
            self.assertEqual(len(calls), plan.steps // 25)
            self.assertIn("done", s["log"])
            self.assertTrue(os.path.exists(os.path.join(tmp, "small_pull.h5")))
            self.assertTrue(os.path.exists(os.path.join(tmp, "small_pull.xmf")))
            self.assertLess(abs(s["energy"]["residual"]) / s["energy"]["scale"], 1e-3)

            r = pmfrag.open_run(s["output_path"])
            self.assertEqual(r.dim, 2)
            self.assertEqual(r.particle_count, plan.n)
            self.assertEqual(len(r), len(plan.frame_times))
            lat = r.lattice()
            first, last = r.frame(0), r.frame(-1)
            np.testing.assert_array_equal(first["positions"], lat["positions"])
            self.assertEqual(first["step"], 0)
            # The last frame is due at t = 4e-6: the first step within dt/2 of it.
            self.assertEqual(last["step"], round(4e-6 / plan.dt))
            self.assertAlmostEqual(last["time"], last["step"] * plan.dt, delta=1e-9 * plan.dt)
            # Run and step are the same integration: bitwise equal states.
            stepped = plan_case.plan()  # a case plans any number of times
            stepped.step(last["step"])
            np.testing.assert_array_equal(last["positions"], stepped.positions())
            np.testing.assert_array_equal(last["velocities"], stepped.velocities())
            np.testing.assert_array_equal(last["forces"], stepped.forces())
            np.testing.assert_array_equal(last["damage"], stepped.damage())
            self.assertEqual(lat["bonds"].shape, (plan.counts["bonds"], 3))
            # Per-particle masses: the class masses here (no /lattice/mass_scale), and the
            # plan's masses() bitwise.
            np.testing.assert_array_equal(
                lat["particle_mass"], lat["motion_class_mass"][lat["motion_class"]])
            np.testing.assert_array_equal(lat["particle_mass"], stepped.masses())
            series = r.series()
            self.assertEqual(list(series)[0], "time")
            self.assertIn("support_fx", series)
            # Rows every 5e-7 s (at the first step within dt/2 of it), plus the final state.
            self.assertEqual(len(series["time"]), plan.series_rows + 1)
            np.testing.assert_allclose(np.diff(series["time"][:-1]), 5e-7, rtol=0, atol=plan.dt)
            self.assertAlmostEqual(series["time"][-1], plan.steps * plan.dt, delta=1e-9 * plan.dt)
            stored = tomllib.loads(r.meta()["case_toml"])  # the resolved case, overrides in
            self.assertEqual(stored["run"]["end_time"], 4e-6)
            self.assertEqual(stored["resolved"]["steps"], plan.steps)
            self.assertEqual(stored["resolved"]["dt"], plan.dt)
            self.assertEqual(len(r.breaks()["time"]), plan.broken_bonds)
            with self.assertRaises(IndexError):
                r.frame(len(r))
            r.close()
            with self.assertRaisesRegex(pmfrag.OutputError, "closed"):
                r.series()

            # A second run does not replace the files unless asked.
            again = pmfrag.load_case(SMALL_PULL, overrides={"run.end_time": 1e-6}).plan()
            with self.assertRaises(pmfrag.OutputError) as e:
                again.run(out_dir=tmp)
            self.assertIn("overwrite=True", str(e.exception))
            self.assertEqual(again.run(out_dir=tmp, overwrite=True)["steps"], again.steps)
            with pmfrag.open_run(os.path.join(tmp, "small_pull.h5")) as r:
                self.assertEqual(len(r), 1)  # frame_interval 5e-6 > end_time: frame 0 only
                self.assertAlmostEqual(r.series()["time"][-1], again.steps * again.dt,
                                       delta=1e-9 * again.dt)

    def test_bad_run_file(self):
        with tempfile.TemporaryDirectory() as tmp:
            with self.assertRaises(pmfrag.OutputError) as e:
                pmfrag.open_run(os.path.join(tmp, "missing.h5"))
            self.assertIn("missing.h5", str(e.exception))
            junk = os.path.join(tmp, "junk.h5")
            with open(junk, "w") as f:
                f.write("not hdf5")
            with self.assertRaisesRegex(pmfrag.OutputError, "not an HDF5 file"):
                pmfrag.open_run(junk)


class Restart(unittest.TestCase):
    """pmfrag.resume(checkpoint): the run of a bond given by targets (E, sigma_t), resumed from
    a real checkpoint, continues bitwise, by stepping and by run(); its stored cases are TOML
    that reads back into the same plan."""

    TARGETS = {"bond[0].k": None, "bond[0].break": None, "bond[0].E": 5.0e10,
               "bond[0].sigma_t": 1.0e7, "run.end_time": 4e-6, "output.frame_interval": 1e-6}

    def test_resumed_plan_continues_bitwise(self):
        case = pmfrag.load_case(SMALL_PULL, overrides=self.TARGETS)
        whole = case.plan()
        whole.step(whole.steps)
        with tempfile.TemporaryDirectory() as tmp:
            first = case.plan()
            self.assertIsNone(first.resumed_from)
            s = first.run(out_dir=tmp, checkpoint_every=1.5e-6)  # at 1.5e-6 and 3e-6 s
            self.assertEqual(s["checkpoints"], 2)
            ck = s["checkpoint_path"]
            self.assertEqual(ck, os.path.join(tmp, "small_pull.checkpoint.h5"))

            stepped = pmfrag.resume(ck)
            self.assertEqual(stepped.resumed_from, ck)
            k = stepped.current_step
            self.assertGreater(k, 0)
            self.assertLess(k, whole.steps)
            self.assertAlmostEqual(stepped.time, 3e-6, delta=stepped.dt)
            self.assertEqual(stepped.dt, whole.dt)
            stepped.step(stepped.steps - k)
            np.testing.assert_array_equal(stepped.positions(), whole.positions())
            np.testing.assert_array_equal(stepped.velocities(), whole.velocities())
            np.testing.assert_array_equal(stepped.damage(), whole.damage())

            # run(): the linked run file beside the checkpoint, as `run --restart` writes it.
            ran = pmfrag.resume(ck)
            r = ran.run()
            self.assertEqual(r["output_path"],
                             os.path.join(tmp, "small_pull_from_step%d.h5" % k))
            np.testing.assert_array_equal(ran.positions(), whole.positions())
            with pmfrag.open_run(r["output_path"]) as f, pmfrag.open_run(s["output_path"]) as g:
                # The last frames of the linked file and of the uninterrupted run's file.
                a, b = f.frame(-1), g.frame(-1)
                self.assertEqual(a["step"], b["step"])
                for key in ("positions", "velocities", "forces", "damage"):
                    np.testing.assert_array_equal(a[key], b[key])
                stored = f.meta()["case_toml"]
            resolved = tomllib.loads(stored)["resolved"]
            self.assertEqual(resolved["restarted_from"], ck)
            self.assertEqual(resolved["restart_step"], k)
            self.assertIn("rock-rock", resolved["bonds"])  # the calibrated targets
            again = pmfrag.load_case_text(stored).plan()
            self.assertEqual(again.dt, whole.dt)
            self.assertEqual(again.counts, whole.counts)

    def test_missing_checkpoint_is_an_output_error(self):
        with tempfile.TemporaryDirectory() as tmp:
            with self.assertRaises(pmfrag.OutputError):
                pmfrag.resume(os.path.join(tmp, "none.checkpoint.h5"))


class Bridge(unittest.TestCase):
    def test_inverse_forward_round_trip(self):
        inv = pmfrag.bridge_inverse(lattice="hex2d", E=3e10, sigma_t=1e7, rho=2650, r0=R0)
        # Stiffness condition: k = sqrt(3) E t / 2 with t = r0.
        self.assertAlmostEqual(inv["k"] / (math.sqrt(3) * 3e10 * R0 / 2), 1, delta=1e-14)
        self.assertEqual(inv["rule"], "stretch")
        self.assertAlmostEqual(inv["critical_stretch"], 0.000334562040086, delta=1e-12)
        self.assertAlmostEqual(inv["E"] / 3e10, 1, delta=1e-12)
        self.assertAlmostEqual(inv["sigma_t"] / 1e7, 1, delta=1e-9)
        fwd = pmfrag.bridge_forward(lattice="hex2d", r0=R0, rho=2650, k=inv["k"], rule="stretch",
                                    critical_stretch=inv["critical_stretch"])
        self.assertAlmostEqual(fwd["E"] / 3e10, 1, delta=1e-12)
        self.assertAlmostEqual(fwd["nu"], 1 / 3, delta=1e-12)
        self.assertAlmostEqual(fwd["sigma_t"] / 1e7, 1, delta=1e-9)
        sh = fwd["shells"][0]
        self.assertAlmostEqual(sh["peak_strain"], 2 ** (1 / 7) - 1, delta=1e-14)
        self.assertAlmostEqual(sh["break_stretch"], inv["critical_stretch"], delta=1e-15)
        # c_L / c_T = sqrt(3) for the hexagonal lattice.
        w = fwd["waves"][0]
        self.assertAlmostEqual(w["longitudinal"] / w["transverse_fast"], math.sqrt(3), delta=1e-9)
        self.assertEqual(fwd["C"].shape, (3, 3))
        self.assertIn("critical_stretch = 0.000334562040086", inv["bond_toml"])

    def test_text_equals_cli(self):
        if not EXE:
            self.skipTest("PMFRAG_EXE not set")
        cli = subprocess.run([EXE, "bridge", "inverse", "--lattice", "hex2d", "--E", "3e10",
                              "--sigma-t", "1e7", "--rho", "2650", "--r0", "0.002"],
                             capture_output=True, text=True, check=True).stdout
        inv = pmfrag.bridge_inverse(lattice="hex2d", E=3e10, sigma_t=1e7, rho=2650, r0=R0)
        self.assertEqual(inv["report"], cli)
        cli = subprocess.run([EXE, "bridge", "forward", "--lattice", "bcc3d", "--r0", "0.002",
                              "--rho", "2700", "--k", "8.66e7", "--pq", "5,10"],
                             capture_output=True, text=True, check=True).stdout
        fwd = pmfrag.bridge_forward(lattice="bcc3d", r0=R0, rho=2700, k=8.66e7, pq=(5, 10))
        self.assertEqual(fwd["report"], cli)
        self.assertAlmostEqual(fwd["cubic"]["zener"], 1.0, delta=1e-12)  # k2 = 2/3 k1

    def test_forward_of_a_case(self):
        reports = pmfrag.bridge_forward(SMALL_PULL)
        self.assertEqual(list(reports), ["rock-rock"])
        r = reports["rock-rock"]
        self.assertAlmostEqual(r["E"] / (2 * 8.66e7 / (math.sqrt(3) * R0)), 1, delta=1e-12)
        self.assertAlmostEqual(r["material"]["density"], 2700)

    def test_targets_in_a_case(self):
        d = free_plate()
        d["bond"][0] = {"phases": ["rock", "rock"], "p": 7, "q": 14, "E": 3e10, "sigma_t": 1e7}
        case = pmfrag.load_case(d)
        self.assertIn("[resolved.bonds.", case.resolved_toml)
        r = pmfrag.bridge_forward(case)["rock-rock"]
        self.assertAlmostEqual(r["E"] / 3e10, 1, delta=1e-12)
        self.assertAlmostEqual(r["sigma_t"] / 1e7, 1, delta=1e-9)


class Errors(unittest.TestCase):
    def test_hierarchy(self):
        kinds = {
            "usage": (pmfrag.UsageError, 1), "case": (pmfrag.CaseError, 2),
            "model": (pmfrag.ModelError, 2), "unstable": (pmfrag.InstabilityError, 3),
            "output": (pmfrag.OutputError, 4), "resources": (pmfrag.ResourceError, 5),
        }
        for kind, (cls, code) in kinds.items():
            self.assertTrue(issubclass(cls, pmfrag.Error))
            self.assertTrue(issubclass(cls, RuntimeError))
            self.assertEqual(cls.exit_code, code)
            self.assertEqual(cls.__module__, "pmfrag")
            with self.assertRaises(cls) as e:
                pmfrag._pmfrag._raise_for_test(kind, "message " + kind)
            self.assertEqual(str(e.exception), "message " + kind)
        with self.assertRaises(pmfrag.ResourceError):
            pmfrag._pmfrag._raise_for_test("bad_alloc", "")

    def test_usage(self):
        with self.assertRaises(pmfrag.UsageError):
            pmfrag.set_threads(0)
        with self.assertRaisesRegex(pmfrag.UsageError, "exactly one of k and G"):
            pmfrag.bridge_forward(lattice="hex2d", r0=R0, rho=2700, k=1e8, G=1.0)
        with self.assertRaisesRegex(pmfrag.UsageError, "file path or a dict"):
            pmfrag.load_case(42)

    def test_model(self):
        # A strength above the lattice's ideal strength cannot be met.
        with self.assertRaises(pmfrag.ModelError) as e:
            pmfrag.bridge_inverse(lattice="hex2d", E=3e10, sigma_t=1e10, rho=2650, r0=R0)
        self.assertIn("pmfrag bridge inverse:", str(e.exception))
        self.assertIn("ideal", str(e.exception))

    def test_instability(self):
        plan = pmfrag.load_case(free_plate(velocity=(1e6, 0.0), brk="never")).plan()
        with self.assertRaisesRegex(pmfrag.InstabilityError, "particle"):
            plan.step(200)
        with tempfile.TemporaryDirectory() as tmp:
            plan = pmfrag.load_case(free_plate(velocity=(1e6, 0.0), brk="never")).plan()
            with self.assertRaisesRegex(pmfrag.InstabilityError, "last state was written"):
                plan.run(out_dir=tmp)

    def test_wait_policy_set_before_the_extension_loads(self):
        env = {k: v for k, v in os.environ.items() if k not in ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT")}
        probe = ("import os, pmfrag; maps = open('/proc/self/maps').read(); "
                 "print(os.environ.get('GOMP_SPINCOUNT'), 'libgomp' in maps)")

        def run(**extra):
            out = subprocess.run([sys.executable, "-c", probe], env=dict(env, **extra),
                                 capture_output=True, text=True, check=True).stdout.split()
            return out[0], out[1] == "True"

        self.assertEqual(run(), (str(pmfrag.SPIN_COUNT), True))  # set; libgomp loaded after
        self.assertEqual(run(GOMP_SPINCOUNT="5"), ("5", True))  # the user's choice is kept
        self.assertEqual(run(OMP_WAIT_POLICY="passive"), ("None", True))
        # numpy (imported by pmfrag's users first, often) does not load libgomp itself.
        out = subprocess.run([sys.executable, "-c", "import numpy; print('libgomp' in "
                              "open('/proc/self/maps').read())"], env=env, capture_output=True,
                             text=True, check=True).stdout.strip()
        self.assertEqual(out, "False")

    def test_wait_policy(self):
        self.assertEqual(pmfrag.SPIN_COUNT, 20000)
        if "OMP_WAIT_POLICY" not in os.environ:
            self.assertIn("GOMP_SPINCOUNT", os.environ)
        with open(pmfrag.__file__) as f:  # __init__ sets the library's value
            self.assertIn('"GOMP_SPINCOUNT", "%d"' % pmfrag.SPIN_COUNT, f.read())


if __name__ == "__main__":
    unittest.main()
