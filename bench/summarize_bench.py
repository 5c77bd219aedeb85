#!/usr/bin/env python3
"""pmfrag (bench_lattice RESULT lines) vs LAMMPS (run_lammps.sh lines) as markdown tables.

Usage: summarize_bench.py PMFRAG_OUTPUT LAMMPS_RUNS
"""
import statistics
import sys
from collections import defaultdict


def kv(line):
    return dict(tok.split("=", 1) for tok in line.split() if "=" in tok)


def main(pm_path, lmp_path):
    pm = {}
    for line in open(pm_path):
        if line.startswith("RESULT "):
            r = kv(line)
            pm[(r["case"], int(r["threads"]))] = r

    lmp = defaultdict(list)  # (style, N, nproc) -> [rate]
    lmp_bg = defaultdict(list)
    for line in open(lmp_path):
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
    for (case, th), r in sorted(pm.items(), key=lambda kv_: (int(kv_[1]["N"]) if "bcc" not in kv_[0][0] else 1e12, kv_[0][1])):
        sp = f"{float(r['speedup']):.2f}x" if th != 1 else "-"
        print(f"| {case} | {r['N']} | {th} | {fmt(float(r['median']), float(r['min']), float(r['max']))} | {sp} "
              f"| {float(r['bytes_per_particle']):.1f} | {r.get('bg_cpu_pct_max', '?')} | {float(r.get('per_cpu_time', 'nan')):.3e} |")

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
    bpp = max(float(r["bytes_per_particle"]) for (c, _), r in pm.items() if c.startswith("hex"))
    checks.append(("2-D bytes per particle <= 120", bpp, bpp <= 120))
    for what, val, ok in checks:
        print(f"- {'MET' if ok else 'NOT MET'}: {what} (measured {val:.3g})")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
