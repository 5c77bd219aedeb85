#!/usr/bin/python3
# ctest "paraview.xdmf": runs the tiny 2-D and 3-D cases with the built pmfrag, computes
# what ParaView must show from the HDF5 file with h5py, then opens each run's .xmf with
# ParaView's own Python (pv_check.py under pvbatch, with a private Xvfb when there is no
# display) and checks counts, arrays, time steps, a Threshold on damage and a rendered PNG.
#
#   test_paraview.py PMFRAG_EXE CASES_DIR WORK_DIR
#
# Exit 77 (ctest SKIP_RETURN_CODE) only when neither pvbatch nor pvpython is installed.
import json
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))), "scripts"))
import pv_display  # noqa: E402  (scripts/pv_display.py: pvbatch under a private Xvfb)

SKIP = 77
HERE = os.path.dirname(os.path.abspath(__file__))
CASES = ("paraview_2d", "paraview_3d", "golden_random2d", "golden_random3d")  # the last two: random networks


def expectations(h5_path):
    """What ParaView should read, from the HDF5 file."""
    with h5py.File(h5_path, "r") as f:
        lattice = f["lattice"]
        n, dim = lattice["positions"].shape
        frames = sorted(f["frames"])
        exp = {"particle_count": int(n), "dim": int(dim), "times": [], "damaged": [],
               "intact_bonds": [], "bounds": []}
        for name in frames:
            g = f["frames"][name]
            x = g["positions"][:]
            exp["times"].append(float(g.attrs["time"]))
            exp["damaged"].append(int(np.count_nonzero(g["damage"][:] > 0)))
            exp["intact_bonds"].append(int(g["intact_bonds"].shape[0]))
            exp["bounds"].append([[float(x[:, d].min()), float(x[:, d].max())]
                                  for d in range(dim)])
        exp["initial_bonds"] = int(lattice["bonds"].shape[0])
    return exp


def main():
    if len(sys.argv) != 4:
        print(__doc__)
        return 2
    pmfrag, cases, work = sys.argv[1:4]
    pv = pv_display.pvbatch()
    if pv is None:
        print("SKIP: neither pvbatch nor pvpython found (Debian: apt-get install paraview "
              "python3-paraview xvfb; scripts/setup.sh installs them)")
        return SKIP
    try:
        with pv_display.private_display() as env:
            return run_cases(pmfrag, cases, work, [pv], env)
    except RuntimeError as e:
        print("FAIL: " + str(e))
        return 1


def run_cases(pmfrag, cases, work, command, env):
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    failed = []
    for case in CASES:
        run = subprocess.run([pmfrag, "run", os.path.join(cases, case + ".toml"), "--out", work,
                              "--threads", "1", "--no-progress", "--overwrite"],
                             capture_output=True, text=True)
        if run.returncode != 0:
            print("FAIL: pmfrag run %s exited %d\n%s%s" % (case, run.returncode, run.stdout,
                                                          run.stderr))
            failed.append(case)
            continue
        h5 = os.path.join(work, case + ".h5")
        exp = expectations(h5)
        print("%s: %d particles, %d-D, %d frames, damaged per frame %s, intact bonds %s of %d"
              % (case, exp["particle_count"], exp["dim"], len(exp["times"]), exp["damaged"],
                 exp["intact_bonds"], exp["initial_bonds"]), flush=True)
        if exp["damaged"][-1] == 0 or exp["intact_bonds"][-1] >= exp["initial_bonds"]:
            print("FAIL: %s does not crack; the test needs damage" % case)
            failed.append(case)
            continue
        expected_json = os.path.join(work, case + "_expected.json")
        with open(expected_json, "w") as f:
            json.dump(exp, f)
        check = subprocess.run(command + [os.path.join(HERE, "pv_check.py"), expected_json,
                                          os.path.join(work, case + ".xmf"),
                                          os.path.join(work, case + ".png")],
                               capture_output=True, text=True, timeout=600, env=env)
        # ParaView's own chatter (e.g. MPI or X warnings) goes to stderr; show it on failure.
        print(check.stdout, end="")
        if check.returncode != 0 or "all checks passed" not in check.stdout:
            print(check.stderr[-4000:], end="")
            print("FAIL: %s: ParaView checks exited %d" % (case, check.returncode))
            failed.append(case)
    if failed:
        print("FAILED: " + ", ".join(failed))
        return 1
    print("paraview.xdmf: all cases passed (images in %s)" % work)
    return 0


if __name__ == "__main__":
    sys.exit(main())
