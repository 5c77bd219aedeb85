#!/usr/bin/python3
"""ctest "paraview.pictures_3d": scripts/pictures_3d.py on a tiny 3-D run; every picture must
carry a title (the case name and the time in microseconds) and a colour bar whose labels
are visible: dark text pixels in the title band at the top and beside the colour bar
(ParaView's default bar text is white, invisible on the white background).

    test_pictures_3d.py PMFRAG_EXE CASE.toml WORK_DIR

Exit 77 (ctest SKIP_RETURN_CODE) when pvbatch or Xvfb is not installed.
"""
import os
import re
import shutil
import subprocess
import sys

import h5py
import matplotlib.image as mpimg
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.join(HERE, "..", "..", "scripts")
FAILS = []


def expect(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        FAILS.append(what)


def dark(pix):
    return pix.max(axis=2) < 0.35  # black text, antialiased


def check_png(path):
    pix = mpimg.imread(path)[..., :3]
    h, w, _ = pix.shape
    name = os.path.basename(path)
    top = int(np.count_nonzero(dark(pix[: h // 12])))
    expect(top > 150, f"{name}: title text in the top band ({top} dark pixels)")
    # the colour bar: the right-most columns of strongly coloured (inferno) pixels
    sat = pix.max(axis=2) - pix.min(axis=2)
    right = sat[:, int(0.8 * w):] > 0.5
    rows, cols = np.nonzero(right)
    if len(cols) == 0:
        expect(False, f"{name}: a colour bar in the right fifth")
        return
    counts = np.bincount(cols)
    bar_cols = np.nonzero(counts > 0.1 * h)[0] + int(0.8 * w)  # tall columns: the bar
    expect(len(bar_cols) > 0, f"{name}: a colour bar ({len(bar_cols)} columns)")
    if len(bar_cols) == 0:
        return
    c0, c1 = bar_cols.min(), bar_cols.max()
    in_bar = np.nonzero(sat[:, c0:c1 + 1].max(axis=1) > 0.5)[0]
    r0, r1 = in_bar.min(), in_bar.max()
    beside = np.r_[int(np.count_nonzero(dark(pix[r0:r1 + 1, c1 + 3:]))),
                   int(np.count_nonzero(dark(pix[r0:r1 + 1, max(c0 - 80, 0):c0 - 3])))]
    expect(beside.max() > 150, f"{name}: colour bar labels visible beside the bar at columns "
           f"{c0}-{c1} ({beside.tolist()} dark pixels right, left)")


def main():
    pmfrag, case, work = sys.argv[1:4]
    if shutil.which("pvbatch") is None and shutil.which("pvpython") is None \
            or shutil.which("Xvfb") is None:
        print("SKIP: pvbatch or Xvfb not installed (scripts/setup.sh)")
        return 77
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    r = subprocess.run([pmfrag, "run", case, "--out", work, "--no-progress"],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    expect(r.returncode == 0, f"pmfrag run exit 0 {r.stderr[-300:]}")
    stem = os.path.splitext(os.path.basename(case))[0]
    run = os.path.join(work, stem + ".h5")
    with h5py.File(run, "r") as f:
        names = sorted(f["frames"])
        t_last = float(f["frames"][names[-1]].attrs["time"])
    out = os.path.join(work, "pictures")
    r = subprocess.run([sys.executable, os.path.join(SCRIPTS, "pictures_3d.py"), run, "--out", out,
                        "--at", repr(t_last)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       text=True)
    expect(r.returncode == 0, f"pictures_3d.py exit 0 {r.stderr[-500:]}")
    titles = re.findall(r"title: (.*)", r.stdout)
    want = f"t = {t_last * 1e6:.4g} \u00b5s"
    expect(len(titles) == 2 and all(t.startswith(stem + ":") and want in t for t in titles),
           f"titles name the case and the time in microseconds ({want}): {titles}")
    k = len(names) - 1
    for kind in ("fracture", "clip"):
        png = os.path.join(out, f"{stem}_{k:06d}_{kind}.png")
        expect(os.path.exists(png), f"{os.path.basename(png)} written")
        if os.path.exists(png):
            check_png(png)
    print(f"{len(FAILS)} failure(s)")
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
