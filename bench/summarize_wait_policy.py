#!/usr/bin/env python3
"""Medians of a wait-policy sweep (bench/measure_wait_policy.sh) as markdown tables.

Usage: summarize_wait_policy.py RUNS_TXT
"cli" lines: wall time [s] of `pmfrag run`, 2-thread / 1-thread time ratio per load.
"RESULT" lines: bench_lattice rate [particle-steps/s], 2-thread / 1-thread rate per load.
"""
import statistics
import sys
from collections import defaultdict


def kv(line):
    return dict(tok.split("=", 1) for tok in line.split() if "=" in tok)


def main(path):
    cli = defaultdict(list)    # (case, policy, threads, load) -> [wall]
    cut = set()                # keys with a run cut off by the timeout (wall is a lower bound)
    bench = defaultdict(list)  # (case, policy, threads, load) -> [rate]
    policies, cli_cases, bench_cases = [], [], []
    for line in open(path):
        if line.startswith("cli "):
            r, store, cases = kv(line), cli, cli_cases
            val = float(r["wall"])
        elif line.startswith("RESULT "):
            r, store, cases = kv(line), bench, bench_cases
            val = float(r["median"])
        else:
            continue
        key = (r["case"], r["policy"], (int(r["threads"]) if r["threads"].isdigit() else r["threads"]), r["load"])
        store[key].append(val)
        if r.get("timeout") == "1":
            cut.add(key)
        if r["policy"] not in policies:
            policies.append(r["policy"])
        if r["case"] not in cases:
            cases.append(r["case"])

    med = lambda v: statistics.median(v) if v else float("nan")
    if cli:
        print("## pmfrag run: wall time [s], median (n); ratio = 1-thread time / 2-thread time"
              " (> 1: 2 threads faster)\n")
        print("(>= : a run was cut off by the timeout, so the time is a lower bound)\n")
        print("| case | policy | unloaded 1 | unloaded 2 | ratio | loaded 1 | loaded 2 | ratio |")
        print("|---|---|---|---|---|---|---|---|")
        for c in cli_cases:
            for p in policies:
                cells = []
                for load in ("unloaded", "loaded"):
                    a, b = cli[(c, p, 1, load)], cli[(c, p, 2, load)]
                    ca, cb = (c, p, 1, load) in cut, (c, p, 2, load) in cut
                    cells += [f"{'>= ' if ca else ''}{med(a):.2f} ({len(a)})",
                              f"{'>= ' if cb else ''}{med(b):.2f} ({len(b)})",
                              f"{'<= ' if cb else ''}{med(a) / med(b):.2f}x"]
                print(f"| {c} | {p} | " + " | ".join(cells) + " |")
        print()
    if bench:
        print("## bench_lattice: particle-steps/s, median over repetitions (n); ratio = 2 threads"
              " / 1 thread\n")
        print("| lattice | policy | unloaded 1 | unloaded 2 | ratio | loaded 1 | loaded 2 | ratio |")
        print("|---|---|---|---|---|---|---|---|")
        for c in bench_cases:
            for p in policies:
                cells = []
                for load in ("unloaded", "loaded"):
                    a, b = bench[(c, p, 1, load)], bench[(c, p, 2, load)]
                    cells += [f"{med(a):.3e} ({len(a)})", f"{med(b):.3e} ({len(b)})",
                              f"{med(b) / med(a):.2f}x"]
                print(f"| {c} | {p} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1])
