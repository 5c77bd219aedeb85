#!/usr/bin/env python3
"""Critical stretch by (p, q): predicted by the bridge, measured in a slow virtual tension test.

For each exponent pair (the paper's (7,14), (5,10), (2,10), (3,5)) of a hex2d lattice with the
same Young's modulus E (so the same bond stiffness k = sqrt(3) E t / 2):

  1. the bond's strain at the force peak, analytic r_m/r0 - 1 = (q/p)^(1/(q-p)) - 1, beside
     the bridge's value, and the lattice's ideal strength (break at the peak);
  2. the inverse bridge: the critical stretch s that gives the target strength sigma_t;
  3. a virtual tension test of a small strip whose bonds break at s: the ends of the even
     rows are held / pulled along x only (so the strip contracts freely: uniaxial stress), the
     pull speed ramps up smoothly and stays far below the wave speed (quasi-static). Stepping
     stops at the first broken bond; the nominal strain (grip displacement / gauge length) and
     the nominal stress (the support's force / (rows x row spacing x thickness)) there are the
     measured critical strain and strength.

Along a row, uniaxial stress is an exact homogeneous equilibrium of the free strip (the
diagonal bonds carry no force), so the measured strain should equal the bridge's predicted
strain at the event (the x-direction strain of the strength estimate, which is s itself) and
the measured stress should equal sigma_t, up to the dynamic error of the finite pull speed.

Usage:
  PYTHONPATH=build/release/python python3 examples/sweep_critical_stretch.py [--out sweep.csv]
      [--E 5e10] [--sigma-t 1e9] [--pairs 7,14 5,10 2,10 3,5] [--columns 21] [--rows 6]
      [--speed 1.0]
Writes one CSV row per pair (columns in COLUMNS below) and prints the table.
"""

import argparse
import csv
import math
import sys
import time

import pmfrag

COLUMNS = [
    "p", "q",
    "peak_strain_analytic",   # (q/p)^(1/(q-p)) - 1
    "peak_strain_bridge",     # the bridge's strain at the force peak of one bond
    "ideal_strength_Pa",      # lattice strength with break at the force peak
    "target_sigma_t_Pa",
    "critical_stretch",       # from the inverse bridge for the target sigma_t
    "predicted_strain",       # bridge: nominal strain along x when the first bond breaks
    "measured_strain",        # virtual tension test: nominal strain at the first break
    "strain_rel_error",
    "measured_stress_Pa",     # virtual tension test: nominal stress at the first break
    "stress_rel_error",       # against the target sigma_t
    "first_break_stretch",    # r / r_rest - 1 of the first broken bond
    "particles", "steps",
]

R0 = 0.002          # [m] lattice spacing (the paper's)
THICKNESS = R0      # [m] plate thickness
DENSITY = 2700.0    # [kg/m^3]
ROW = math.sqrt(3) / 2 * R0


def tension_case(p, q, k, s, columns, rows, speed, expected_strain):
    """A hex strip of `columns` sites per row and `rows` rows, pulled along x.

    Even rows run from x = 0 to L = (columns - 1) r0, odd rows (shifted by r0/2) from r0/2 to
    L + r0/2, so every row is a chain of the same length. The four row ends are held or pulled
    along x with the velocity of the homogeneous stretch, v(x) = speed(t) x / L, so the strip
    deforms affinely from the first step; y is free everywhere (uniaxial stress).
    """
    length = (columns - 1) * R0
    mass = DENSITY * math.sqrt(3) / 2 * R0 ** 2 * THICKNESS
    c_l = math.sqrt(9 / 8 * k * R0 ** 2 / mass)
    transit = length / c_l
    ramp = 10 * transit                                       # smooth start: no stress pulse
    end = ramp / 2 + 1.5 * expected_strain * length / speed  # well past the expected break
    g = 0.25 * R0                                             # half-width of a grip column

    def column(name, x):
        return {"name": name, "region": {"type": "rectangle", "lo": [x - g, -g],
                                         "hi": [x + g, rows * ROW]}}

    def pull(group, x):
        return {"group": group, "type": "velocity",
                "vx": {"t": [0.0, ramp], "value": [0.0, speed * x / length]}}

    return {
        "run": {"name": "tension_%d_%d" % (p, q), "end_time": end},
        "lattice": {"kind": "hex2d", "r0": R0, "thickness": THICKNESS},
        "phase": [{"name": "rock", "density": DENSITY}],
        "bond": [{"phases": ["rock", "rock"], "p": p, "q": q, "k": k,
                  "break": "stretch", "critical_stretch": s}],
        "specimen": {"phase": "rock", "shape": {"type": "rectangle", "lo": [0.0, 0.0],
                                                "hi": [length + 0.5 * R0, (rows - 1) * ROW]}},
        "group": [
            column("left_even", 0.0), column("left_odd", 0.5 * R0),
            column("right_even", length), column("right_odd", length + 0.5 * R0),
            {"name": "left", "region": {"type": "rectangle", "lo": [-g, -g],
                                        "hi": [0.5 * R0 + g, rows * ROW]}},
        ],
        "boundary": [
            {"group": "left_even", "type": "fixed", "components": ["x"]},
            pull("left_odd", 0.5 * R0),
            pull("right_even", length),
            pull("right_odd", length + 0.5 * R0),
        ],
        "probe": [{"name": "support", "type": "group", "group": "left"}],
    }


def first_break(plan):
    """Steps until the first bond breaks; returns (strain, stress, bond stretch)."""
    groups = plan.groups()
    left, right = groups["left_even"], groups["right_even"]
    start = plan.positions()
    x0 = start[:, 0]
    rows_total = len(set(round(y / ROW) for y in start[:, 1]))
    gauge = x0[right].mean() - x0[left].mean()
    plan.step(plan.steps, callback=lambda pl: pl.broken_bonds == 0, every=1)
    if plan.broken_bonds == 0:
        raise RuntimeError("no bond broke before the end time")
    x = plan.positions()[:, 0]
    strain = (x[right].mean() - x[left].mean()) / gauge - 1
    force = plan.probe_forces()["support"][0]      # the strip pulls the support along +x
    stress = force / (rows_total * ROW * THICKNESS)
    events = plan.take_break_events()
    return strain, stress, float(events["stretch"][0]) - 1


def sweep(E, sigma_t, pairs, columns, rows, speed):
    k = math.sqrt(3) * E * THICKNESS / 2
    out = []
    for p, q in pairs:
        peak = pmfrag.bridge_forward(lattice="hex2d", r0=R0, rho=DENSITY, k=k, pq=(p, q))
        inv = pmfrag.bridge_inverse(lattice="hex2d", E=E, sigma_t=sigma_t, rho=DENSITY, r0=R0,
                                    pq=(p, q))
        s = inv["critical_stretch"]
        along_x = inv["forward"]["strength"]["directions"][0]  # x: along a row
        predicted = along_x["strain"]
        plan = pmfrag.load_case(tension_case(p, q, inv["k"], s, columns, rows, speed,
                                             predicted)).plan()
        strain, stress, stretch = first_break(plan)
        out.append({
            "p": p, "q": q,
            "peak_strain_analytic": (q / p) ** (1 / (q - p)) - 1,
            "peak_strain_bridge": peak["shells"][0]["peak_strain"],
            "ideal_strength_Pa": peak["sigma_t"],
            "target_sigma_t_Pa": sigma_t,
            "critical_stretch": s,
            "predicted_strain": predicted,
            "measured_strain": strain,
            "strain_rel_error": strain / predicted - 1,
            "measured_stress_Pa": stress,
            "stress_rel_error": stress / sigma_t - 1,
            "first_break_stretch": stretch,
            "particles": plan.n,
            "steps": plan.current_step,
        })
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="sweep_critical_stretch.csv")
    ap.add_argument("--E", type=float, default=5e10, help="Young's modulus [Pa]")
    ap.add_argument("--sigma-t", type=float, default=1e9, help="target strength [Pa]")
    ap.add_argument("--pairs", nargs="+", default=["7,14", "5,10", "2,10", "3,5"])
    ap.add_argument("--columns", type=int, default=21, help="sites per even row")
    ap.add_argument("--rows", type=int, default=6)
    ap.add_argument("--speed", type=float, default=1.0, help="pull speed [m/s]")
    a = ap.parse_args(argv)
    pairs = [tuple(int(v) for v in pq.split(",")) for pq in a.pairs]
    t0 = time.time()
    rows = sweep(a.E, a.sigma_t, pairs, a.columns, a.rows, a.speed)
    with open(a.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({c: ("%.10g" % r[c]) if isinstance(r[c], float) else r[c] for c in COLUMNS})
    print("(p,q)   peak strain (analytic, bridge)  ideal sigma_t  crit. stretch  "
          "strain pred/meas        stress meas (rel err)")
    for r in rows:
        print("(%d,%d)  %.6f %.6f  %10.4g Pa  %.6f  %.6f / %.6f (%+.2f%%)  %10.4g Pa (%+.2f%%)" % (
            r["p"], r["q"], r["peak_strain_analytic"], r["peak_strain_bridge"],
            r["ideal_strength_Pa"], r["critical_stretch"], r["predicted_strain"],
            r["measured_strain"], 100 * r["strain_rel_error"], r["measured_stress_Pa"],
            100 * r["stress_rel_error"]))
    print("wrote %s (%.2f s)" % (a.out, time.time() - t0))
    return 0


if __name__ == "__main__":
    sys.exit(main())
