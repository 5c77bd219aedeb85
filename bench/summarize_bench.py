#!/usr/bin/env python3
"""pmfrag (bench_lattice RESULT lines) vs LAMMPS (run_lammps.sh lines) as markdown tables.

Usage: summarize_bench.py PMFRAG_OUTPUT [LAMMPS_RUNS]
Without LAMMPS_RUNS (run_bench.sh PEERS=none) only the pmfrag tables and targets are printed.
RESULT lines carry load=unloaded|loaded (bench_lattice --loaded); older lines without it are
read as unloaded.
"""
import statistics
import sys
from collections import defaultdict


def kv(line):
    return dict(tok.split("=", 1) for tok in line.split() if "=" in tok)


def th_key(v):
    return int(v) if v.isdigit() else v  # "2t": 2 threads with pm::ThreadTuner


def main(pm_path, lmp_path=None):
    pm = {}       # (case, threads) -> unloaded result
    loaded = {}   # (case, threads) -> loaded result
    for line in open(pm_path):
        if line.startswith("RESULT "):
            r = kv(line)
            (loaded if r.get("load") == "loaded" else pm)[(r["case"], th_key(r["threads"]))] = r

    lmp = defaultdict(list)  # (style, N, nproc) -> [rate]
    lmp_bg = defaultdict(list)
    for line in (open(lmp_path) if lmp_path else []):
        if line.startswith("lammps "):
            r = kv(line)
            key = (r["style"], int(r["N"]), int(r["nproc"]))
            lmp[key].append(float(r["atom_steps_per_s"]))
            lmp_bg[key].append(float(r["bg_cpu_pct"]))

    def lstat(key):
        v = lmp.get(key)
        if not v:
            return None
        return statistics.median(v), min(v), max(v), len(v), max(lmp_bg[key])

    def fmt(m, lo, hi):
        return f"{m:.3e} ({lo:.2e} - {hi:.2e})"

    print("## pmfrag bench_lattice (Simulation::step, particle-steps/s: median (min - max))\n")
    print("| case | N | threads | median (min - max) | speed-up 2/1 | B/particle | bg CPU % max | per CPU-second of our threads |")
    print("|---|---|---|---|---|---|---|---|")
    for (case, th), r in sorted(pm.items(), key=lambda kv_: (int(kv_[1]["N"]) if "bcc" not in kv_[0][0] else 1e12, str(kv_[0][1]))):
        sp = f"{float(r['speedup']):.2f}x" if th != 1 else "-"
        print(f"| {case} | {r['N']} | {th} | {fmt(float(r['median']), float(r['min']), float(r['max']))} | {sp} "
              f"| {float(r['bytes_per_particle']):.1f} | {r.get('bg_cpu_pct_max', '?')} | {float(r.get('per_cpu_time', 'nan')):.3e} |")

    if loaded:
        order = ("hex1e4", "hex1e5", "hex1e6", "bcc1e5")
        print("\n## Loaded and unloaded (one competing busy process, forked by bench_lattice)\n")
        print("(2t: 2 threads with the adaptive thread count, pmfrag run's default; ratios against 1"
              " thread under the same load)\n")
        print("| case | N | load | 1 thread | 2 threads | 2/1 | 2t | 2t/1 | competitor CPU % (1 / 2 / 2t) |")
        print("|---|---|---|---|---|---|---|---|---|")
        f = lambda r: float(r["median"]) if r else float("nan")
        for case in order:
            for name, src in (("unloaded", pm), ("loaded", loaded)):
                a, b, c = src.get((case, 1)), src.get((case, 2)), src.get((case, "2t"))
                if not a:
                    continue
                comp = " / ".join(r.get("competitor_cpu_pct", "?") if r else "-" for r in (a, b, c))
                print(f"| {case} | {a['N']} | {name} | {f(a):.3e} | {f(b):.3e} | {f(b) / f(a):.2f}x "
                      f"| {f(c):.3e} | {f(c) / f(a):.2f}x | {comp if name == 'loaded' else '-'} |")

    if lmp_path is None:
        print_targets(pm, loaded)
        return

    print("\n## pmfrag vs LAMMPS, same lattice, same run (atom-steps/s: median (min - max))\n")
    print("| N | pmfrag threads / LAMMPS ranks | pmfrag | LAMMPS bond/table | ratio | LAMMPS mie/cut | ratio | LAMMPS bg CPU % max |")
    print("|---|---|---|---|---|---|---|---|")
    for case, n_lmp in (("hex1e6", 999894), ("hex1e5", 99960), ("hex1e4", 10044)):
        for th in (1, 2):
            r = pm.get((case, th))
            t = lstat(("table", n_lmp, th))
            m = lstat(("mie", n_lmp, th))
            if r is None or (t is None and m is None):
                continue
            pmed = float(r["median"])
            cells = [f"{n_lmp}", f"{th}", fmt(pmed, float(r["min"]), float(r["max"]))]
            bgs = []
            for s in (t, m):
                if s is None:
                    cells += ["-", "-"]
                else:
                    cells += [fmt(*s[:3]) + f" n={s[3]}", f"{pmed / s[0]:.1f}x"]
                    bgs.append(s[4])
            cells.append(f"{max(bgs):.0f}")
            print("| " + " | ".join(cells) + " |")

    print_targets(pm, loaded)


def print_targets(pm, loaded):
    print("\n## Targets\n")
    def med(case, th):
        r = pm.get((case, th))
        return float(r["median"]) if r else float("nan")
    checks = [
        ("2-D N=1e6, 1 core >= 1.0e8 particle-steps/s", med("hex1e6", 1), med("hex1e6", 1) >= 1e8),
        ("3-D BCC N=1e5, 1 core >= 4.0e7 particle-steps/s", med("bcc1e5", 1), med("bcc1e5", 1) >= 4e7),
    ]
    for case in ("hex1e4", "hex1e5", "hex1e6", "bcc1e5"):
        if (case, 2) in pm:
            s = float(pm[(case, 2)]["speedup"])
            checks.append((f"{case}: 2 threads >= 1.8x 1 thread", s, s >= 1.8))
    for case in ("hex1e4", "hex1e5", "hex1e6", "bcc1e5"):
        for th in (2, "2t"):
            if (case, 1) in loaded and (case, th) in loaded:
                s = float(loaded[(case, th)]["median"]) / float(loaded[(case, 1)]["median"])
                checks.append((f"{case} loaded: {th} threads >= 0.9x 1 thread", s, s >= 0.9))
    bpp = max(float(r["bytes_per_particle"]) for (c, _), r in pm.items() if c.startswith("hex"))
    checks.append(("2-D bytes per particle <= 120", bpp, bpp <= 120))
    for what, val, ok in checks:
        print(f"- {'MET' if ok else 'NOT MET'}: {what} (measured {val:.3g})")


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    main(*sys.argv[1:])
