#!/usr/bin/python3
"""The flip/zero-fill trial of doc/robustness.md through the real command line.

    scripts/corruption_trial.py PMFRAG SOURCE_DIR WORK_DIR [--checkpoints N] [--run-files M]
                                [--report-every K] [--seed S]

Runs fuzz/seeds/tiny_impact.toml once with a mid-run checkpoint, then damages copies of the
checkpoint and of the run file (20 random bytes past the HDF5 signature, each XORed with a
random non-zero byte in odd trials or set to zero in even ones) and feeds them to
`pmfrag run --restart`, `pmfrag fragments` and (every K-th run file) `pmfrag report`.

Each outcome is one of: refused (exit 4 with a message), identical (exit 0 and the output is
bitwise the undamaged file's, or, for the report, every dataset and attribute of the damaged
file reads equal to the undamaged one: the bytes hit unused space), or SILENT (exit 0 with
different data: the defect this trial looks for). Any other exit code is counted as well.
Exit status 1 if anything was silent or ended otherwise than 0 or 4."""
import argparse
import glob
import os
import random
import shutil
import subprocess
import sys

import h5py
import numpy as np


def run(exe, args, log=None):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    p = subprocess.run([exe] + args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       env=env, timeout=300)
    return p.returncode, p.stdout.decode("utf-8", "replace")


def digest(path, skip="/meta/created"):
    """Every dataset's bytes and every attribute, by name (raises on unreadable content)."""
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            key = "/" + name
            for a, v in obj.attrs.items():
                if key != skip:  # its hash attribute changes with the time too
                    out[key + "@" + a] = np.asarray(v).tobytes()
            if isinstance(obj, h5py.Dataset) and key != skip:
                out[key] = np.asarray(obj[()]).tobytes()
        f.visititems(visit)
        for a, v in f.attrs.items():
            out["/@" + a] = np.asarray(v).tobytes()
    return out


def damage(clean, trial, rng):
    b = bytearray(clean)
    for _ in range(20):
        at = rng.randrange(8, len(b))
        b[at] = b[at] ^ rng.randrange(1, 256) if trial % 2 else 0
    return bytes(b)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("exe")
    ap.add_argument("source")
    ap.add_argument("work")
    ap.add_argument("--checkpoints", type=int, default=100)
    ap.add_argument("--run-files", type=int, default=200)
    ap.add_argument("--report-every", type=int, default=1)
    ap.add_argument("--seed", type=int, default=15)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    shutil.rmtree(a.work, ignore_errors=True)
    clean = os.path.join(a.work, "clean")
    case = os.path.join(a.source, "fuzz", "seeds", "tiny_impact.toml")
    code, log = run(a.exe, ["run", case, "--out", clean, "--no-progress",
                            "--checkpoint-every", "3e-6"])  # one, at step 61 of 82
    if code != 0:
        sys.exit(f"the undamaged run failed ({code}):\n{log}")
    bad = 0

    # Checkpoints: always restarted from the same path, so the stored restarted_from matches.
    ck_dir = os.path.join(a.work, "ck")
    os.makedirs(ck_dir)
    ck = os.path.join(ck_dir, "tiny_impact.checkpoint.h5")
    ck_bytes = open(os.path.join(clean, "tiny_impact.checkpoint.h5"), "rb").read()

    def restart(data):
        with open(ck, "wb") as f:
            f.write(data)
        out = os.path.join(a.work, "restart_out")
        shutil.rmtree(out, ignore_errors=True)
        code, log = run(a.exe, ["run", "--restart", ck, "--out", out, "--no-progress"])
        files = [p for p in glob.glob(os.path.join(out, "*.h5")) if "checkpoint" not in p]
        return code, log, (digest(files[0]) if code == 0 and len(files) == 1 else None)

    code, log, reference = restart(ck_bytes)
    if code != 0 or reference is None:
        sys.exit(f"the undamaged restart failed ({code}):\n{log}")
    tally = {}
    examples = []
    for trial in range(a.checkpoints):
        code, log, got = restart(damage(ck_bytes, trial, rng))
        kind = ("refused" if code == 4 else
                ("identical" if got == reference else "SILENT") if code == 0 else f"exit {code}")
        tally[kind] = tally.get(kind, 0) + 1
        if code == 4 and len(examples) < 4:
            examples.append(log.strip().splitlines()[-1])
        if kind not in ("refused", "identical"):
            bad += 1
            print(f"checkpoint trial {trial}: {kind}\n{log}")
    print(f"restart from {a.checkpoints} damaged checkpoints: {tally}")

    # Run files, through fragments (CSV compared) and report.
    runs = os.path.join(a.work, "runs")
    os.makedirs(runs)
    rf = os.path.join(runs, "tiny_impact.h5")
    run_bytes = open(os.path.join(clean, "tiny_impact.h5"), "rb").read()
    shutil.copy(os.path.join(clean, "tiny_impact.h5"), rf)
    code, log = run(a.exe, ["fragments", rf])
    if code != 0:
        sys.exit(f"fragments of the undamaged run failed:\n{log}")
    csvs = sorted(glob.glob(os.path.join(runs, "*.csv")))
    reference_csv = [open(p, "rb").read() for p in csvs]
    reference_file = digest(rf)
    tally_f, tally_r = {}, {}
    for trial in range(a.run_files):
        for p in glob.glob(os.path.join(runs, "*")):
            shutil.rmtree(p) if os.path.isdir(p) else os.remove(p)
        with open(rf, "wb") as f:
            f.write(damage(run_bytes, trial, rng))
        code, log = run(a.exe, ["fragments", rf])
        same = code == 0 and [open(p, "rb").read() for p in csvs] == reference_csv
        kind = "refused" if code == 4 else ("identical" if same else "SILENT") if code == 0 \
            else f"exit {code}"
        tally_f[kind] = tally_f.get(kind, 0) + 1
        if kind not in ("refused", "identical"):
            bad += 1
            print(f"fragments, run-file trial {trial}: {kind}\n{log}")
        if trial % a.report_every:
            continue
        code, log = run(a.exe, ["report", runs])
        if code == 0:
            try:
                kind = "identical" if digest(rf) == reference_file else "SILENT"
            except Exception as e:  # unreadable, yet the report said 0
                kind = f"SILENT ({e})"
        else:
            kind = "refused" if code == 4 else f"exit {code}"
        tally_r[kind] = tally_r.get(kind, 0) + 1
        if kind not in ("refused", "identical"):
            bad += 1
            print(f"report, run-file trial {trial}: {kind}\n{log}")
    print(f"fragments of {a.run_files} damaged run files: {tally_f}")
    print(f"report of {sum(tally_r.values())} damaged run files: {tally_r}")
    print("example refusals:\n  " + "\n  ".join(examples))
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
