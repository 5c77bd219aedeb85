#!/usr/bin/python3
"""Runs the shipped cases (cases/manifest.toml) through the pmfrag Python module.

Usage: run_cases.py [--out DIR] [--reduced] [--only NAME ...] [--threads N] [--no-sweep]

Each case's run file goes to DIR/NAME.h5 (+ .xmf, _series.csv); DIR/cases_summary.csv and
DIR/cases_summary.md hold one row per case: particles, steps, wall time, rate, broken bonds,
the energy-ledger residual, the fragment summary at the last frame and, for the
interpenetration demonstration, the closest approach of unbonded particles. The drop-weight
sweep adds DIR/t10_ecs.csv and the fit t10 = A (1 - exp(-b Ecs)). --reduced runs the short
versions the test suite uses. Needs PYTHONPATH to reach the module (build/release/python).
DIR/summary.json (schema pmfrag-report-1, doc/report.md) lets `pmfrag report DIR` picture
every case at its last frame, with the ledger checks, the passing curves and the t10-Ecs
curve.
"""
import argparse
import csv
import math
import os
import sys
import time
import tomllib

import numpy as np

pmfrag = None  # imported in main(), after OMP_NUM_THREADS is set

HERE = os.path.dirname(os.path.abspath(__file__))
CASES = os.path.join(os.path.dirname(HERE), "cases")


def intact_pairs(run, frame):
    """Intact bonds (i, j) at a frame: the lattice's bonds minus those broken by its step."""
    bonds = run.lattice()["bonds"][:, :2].astype(np.int64)
    ev = run.breaks()
    broken = set()
    for i, j, step in zip(ev["i"], ev["j"], ev["step"]):
        if step <= frame["step"]:
            broken.add((min(i, j), max(i, j)))
    keep = [(min(i, j), max(i, j)) not in broken for i, j in bonds]
    return bonds[np.array(keep, dtype=bool)] if len(bonds) else bonds


def interpenetration(run, r0):
    """Smallest distance between two particles not joined by an intact bond at each frame
    after the first, in units of r0, and the number of such pairs closer than 0.1 r0 (the
    paper's activation distance r1; in the initial lattice no unbonded pair is closer than
    r0, and two particles that pass through each other are seen this close)."""
    from scipy.spatial import cKDTree
    rows = []
    for k, info in enumerate(run.frames):
        if k == 0:
            continue
        f = run.frame(k)
        x = f["positions"]
        bonded = {(int(i), int(j)) for i, j in intact_pairs(run, f)}
        pairs = cKDTree(x).query_pairs(r=0.99 * r0, output_type="ndarray")
        dmin, close = math.inf, 0
        for i, j in pairs:
            key = (min(i, j), max(i, j))
            if key in bonded:
                continue
            d = float(np.linalg.norm(x[i] - x[j])) / r0
            dmin = min(dmin, d)
            close += d < 0.1
        rows.append((info["time"], dmin, close))
    return rows


def run_one(entry, out, reduced, threads, extra=None):
    overrides = dict(entry.get("overrides", {}))
    for key in entry.get("remove", []):
        overrides[key] = None  # back to the default (e.g. frame_times for frame_interval)
    if reduced:
        overrides.update(entry.get("reduced", {}))
    if extra:
        overrides.update(extra)
    case = pmfrag.load_case(os.path.join(CASES, entry["file"]), overrides=overrides)
    plan = case.plan()
    t0 = time.perf_counter()
    summary = plan.run(out_dir=out, overwrite=True, progress=False)
    wall = time.perf_counter() - t0
    name = plan.name
    path = os.path.join(out, name + ".h5")
    row = {"case": entry["name"], "particles": plan.counts["particles"], "steps": plan.steps,
           "wall_s": round(wall, 3), "rate": plan.counts["particles"] * plan.steps / wall}
    with pmfrag.open_run(path) as run:
        series = run.series()
        row["broken_bonds"] = int(series["broken_bonds"][-1])
        scale = max(np.max(np.abs(series["work"])), np.max(series["kinetic"] + series["bond"]))
        row["ledger_residual"] = float(abs(series["residual"][-1]) / scale) if scale > 0 else 0.0
        fr = run.fragments(phases=entry.get("fragments_phases", []))
        passing = os.path.join(out, name + "_passing.csv")
        with open(passing, "w", newline="") as f:  # cumulative mass passing against size
            w = csv.writer(f)
            w.writerow(["size_mm", "passing_percent"])
            sizes = np.sort(fr["sizes"])
            masses = np.array(fr["masses"])[np.argsort(fr["sizes"])]
            cum = np.cumsum(masses) / max(masses.sum(), 1e-300)
            for d, p in zip(sizes, cum):
                w.writerow([1e3 * d, 100 * p])
        row["passing_file"] = os.path.basename(passing)
        row.update({"fragments": fr["count"], "debris": fr["debris_count"],
                    "largest_fraction": fr["largest_mass_fraction"], "t10": fr["t10"],
                    "Ecs_J_per_kg": fr["specific_energy"]})
        if "interpenetration" in entry.get("measure", []):
            rows = interpenetration(run, run.lattice()["r0"])
            row["min_unbonded_r0"] = min(r[1] for r in rows)
            row["pairs_below_r1"] = max(r[2] for r in rows)
    row["file"] = os.path.relpath(path, out)
    return row


def sweep(manifest, out, reduced, threads):
    sw = manifest["sweep"]
    entry = next(c for c in manifest["case"] if c["name"] == sw["case"])
    speeds = sw["reduced_speeds"] if reduced else sw["speeds"]
    rows = []
    for v in speeds:
        name = f"{sw['case']}_v{int(v)}"
        extra = {"run.name": name, "initial_velocity": [{"group": sw["group"], "vy": -v}]}
        r = run_one(dict(entry, name=name), out, reduced, threads, extra)
        rows.append((v, r["Ecs_J_per_kg"], r["t10"], r["fragments"], r["largest_fraction"]))
        print(f"  sweep v = {v:g} m/s: Ecs = {r['Ecs_J_per_kg']:.4g} J/kg, t10 = {r['t10']:.3g} %")
    with open(os.path.join(out, "t10_ecs.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["speed_m_per_s", "Ecs_J_per_kg", "Ecs_kWh_per_t", "t10_percent",
                    "fragments", "largest_fraction"])
        for v, e, t10, n, lf in rows:
            w.writerow([v, e, e / 3600.0, t10, n, lf])
    fit = None
    if len(rows) >= 3:
        from scipy.optimize import curve_fit
        ecs = np.array([r[1] for r in rows]) / 3600.0  # kWh/t, the comminution unit
        t10 = np.array([r[2] for r in rows])
        try:
            (A, b), _ = curve_fit(lambda e, A, b: A * (1 - np.exp(-b * e)), ecs, t10,
                                  p0=[max(t10.max(), 1.0), 1.0 / max(ecs.mean(), 1e-9)],
                                  bounds=([0.0, 0.0], [100.0, np.inf]), maxfev=20000)
            fit = (A, b)
            print(f"  fit t10 = A (1 - exp(-b Ecs)): A = {A:.4g} %, b = {b:.4g} t/kWh")
            with open(os.path.join(out, "t10_ecs_fit.txt"), "w") as f:
                f.write(f"t10 = A (1 - exp(-b Ecs)), Ecs in kWh/t: A = {A:.6g} %, b = {b:.6g} t/kWh "
                        f"({len(rows)} runs)\n")
        except RuntimeError as e:
            print(f"  fit failed: {e}")
    return rows, fit


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="cases_out")
    ap.add_argument("--reduced", action="store_true")
    ap.add_argument("--only", nargs="*", default=None)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--no-sweep", action="store_true")
    args = ap.parse_args()
    if args.threads:
        os.environ["OMP_NUM_THREADS"] = str(args.threads)  # read when libgomp loads
    global pmfrag
    import pmfrag as module
    pmfrag = module
    with open(os.path.join(CASES, "manifest.toml"), "rb") as f:
        manifest = tomllib.load(f)
    os.makedirs(args.out, exist_ok=True)
    rows = []
    for entry in manifest["case"]:
        if args.only and entry["name"] not in args.only:
            continue
        print(f"{entry['name']} ...", flush=True)
        row = run_one(entry, args.out, args.reduced, args.threads)
        rows.append(row)
        print("  " + ", ".join(f"{k} = {v:.4g}" if isinstance(v, float) else f"{k} = {v}"
                               for k, v in row.items()), flush=True)
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    with open(os.path.join(args.out, "cases_summary.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(args.out, "cases_summary.md"), "w") as f:
        f.write("| " + " | ".join(keys) + " |\n|" + "---|" * len(keys) + "\n")
        for r in rows:
            f.write("| " + " | ".join(f"{r[k]:.4g}" if isinstance(r.get(k), float)
                                      else str(r.get(k, "")) for k in keys) + " |\n")
    fit = None
    if not args.no_sweep and not args.only:
        print("drop-weight sweep ...", flush=True)
        _, fit = sweep(manifest, args.out, args.reduced, args.threads)
    write_summary(args.out, rows, fit, args.reduced)
    return 0


def write_summary(out, rows, fit, reduced):
    """DIR/summary.json for `pmfrag report DIR` (schema pmfrag-report-1, doc/report.md)."""
    import datetime
    import json
    import platform
    checks, series, runs, files = [], [], [], []
    for r in rows:
        checks.append({"quantity": f"{r['case']}: |ledger residual| / energy scale",
                       "value": r["ledger_residual"], "reference": 0.0, "unit": "-",
                       "error": r["ledger_residual"], "tolerance": 0.02,
                       "pass": r["ledger_residual"] <= 0.02,
                       "note": "energy balance at the end of the run (doc/model.md)"})
        runs.append({"label": r["case"], "file": r["file"], "time": None, "group": "cases"})
        series.append({"name": r["case"] + "_passing", "title": r["case"] + ": mass passing",
                       "file": r["passing_file"], "x": "size_mm", "y": ["passing_percent"],
                       "xlabel": "fragment size [mm]", "ylabel": "cumulative mass passing [%]",
                       "log_x": True, "log_y": False, "group": "fragments"})
        files += [r["file"], r["passing_file"]]
    notes = [f"{r['case']}: {r['particles']} particles, {r['steps']} steps, {r['wall_s']} s, "
             f"{r['broken_bonds']} broken bonds, {r['fragments']} fragments "
             f"(largest {100 * r['largest_fraction']:.1f} %), t10 {r['t10']:.3g} %"
             for r in rows]
    if os.path.exists(os.path.join(out, "t10_ecs.csv")):
        series.append({"name": "t10_ecs", "title": "drop-weight sweep: t10 against Ecs",
                       "file": "t10_ecs.csv", "x": "Ecs_kWh_per_t", "y": ["t10_percent"],
                       "xlabel": "Ecs [kWh/t]", "ylabel": "t10 [%]", "log_x": False,
                       "log_y": False, "group": "sweep"})
        files.append("t10_ecs.csv")
        if fit:
            notes.append(f"t10 = A (1 - exp(-b Ecs)): A = {fit[0]:.4g} %, b = {fit[1]:.4g} t/kWh")
    with open(os.path.join(CASES, "manifest.toml")) as f:
        manifest_text = f.read()
    with open("/proc/loadavg") as f:
        loadavg = f.read().strip()
    j = {"schema": "pmfrag-report-1", "kind": "run",
         "title": "The paper's cases" + (" (reduced)" if reduced else ""),
         "written": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
         "pmfrag_version": pmfrag.__version__, "build_info": pmfrag.build_info(),
         "machine": {"cpu": platform.processor() or platform.machine(),
                     "cores": os.cpu_count(), "loadavg": loadavg},
         "input": {"file": "cases/manifest.toml", "text": manifest_text},
         "checks": checks, "limits": [], "notes": notes, "series": series, "fields": [],
         "runs": runs, "result_toml": "",
         "files": files + [f for f in ("cases_summary.csv", "cases_summary.md")
                           if os.path.exists(os.path.join(out, f))]}
    tmp = os.path.join(out, "summary.json.tmp")
    with open(tmp, "w") as f:
        json.dump(j, f, indent=2)
    os.replace(tmp, os.path.join(out, "summary.json"))


if __name__ == "__main__":
    sys.exit(main())
