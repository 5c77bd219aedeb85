#!/usr/bin/python3
"""Crack directions of a 2-D run: the measure of validation/strength_test.hpp (CrackPath) on
a run file's break events, up to a time.

Each broken bond's midpoint (initial configuration, from the run file's /lattice/positions)
gets the local crack direction: the principal axis of the broken-bond midpoints within 3 r0
of it (at least 4 points, elongation 1 - l2/l1 >= 0.6; blobs and isolated breaks give none).
Printed: the number of segments, the share within 5 degrees of a hex2d row (0, 60, 120
degrees; 1/6 = 0.167 for a crack that ignores those directions), the mean angle from the
nearest row (15 for uniform), and the mean angle of the segments from the y axis (0: the
crack runs along y, normal to a pull along x).

usage: crack_directions.py RUN.h5 [--until T] [--r0 R0]
"""
import argparse
import math

import h5py
import numpy as np


def crack_directions(mid, r0):
    rho2 = 9.0 * r0 * r0
    rows, from_y = [], []
    for p in mid:
        d2 = ((mid - p) ** 2).sum(axis=1)
        q = mid[d2 <= rho2]
        if len(q) < 4:
            continue
        c = q - q.mean(axis=0)
        sxx, syy, sxy = (c[:, 0] ** 2).sum(), (c[:, 1] ** 2).sum(), (c[:, 0] * c[:, 1]).sum()
        half, dev = 0.5 * (sxx + syy), math.hypot(0.5 * (sxx - syy), sxy)
        l1, l2 = half + dev, half - dev
        if not l1 > 0 or 1.0 - l2 / l1 < 0.6:
            continue
        alpha = 0.5 * math.degrees(math.atan2(2 * sxy, sxx - syy))
        d = alpha % 60.0
        rows.append(min(d, 60.0 - d))
        a = (alpha - 90.0) % 180.0
        from_y.append(min(a, 180.0 - a))
    return np.array(rows), np.array(from_y)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run")
    ap.add_argument("--until", type=float, default=None, help="only breaks up to this time [s]")
    ap.add_argument("--r0", type=float, default=None, help="nominal spacing [m] (default: the "
                    "rest length of the first bond class)")
    a = ap.parse_args()
    with h5py.File(a.run, "r") as f:
        x = f["lattice/positions"][:, :2]
        i, j, t = f["breaks/i"][:], f["breaks/j"][:], f["breaks/time"][:]
        r0 = a.r0 or float(f["lattice/bond_classes/rest_length"][1])
    keep = t <= a.until if a.until is not None else np.ones(len(t), bool)
    mid = 0.5 * (x[i[keep]] + x[j[keep]])
    rows, from_y = crack_directions(mid, r0)
    if len(rows) == 0:
        print("%s: %d broken bonds, no crack segment" % (a.run, len(mid)))
        return
    print("%s: %d broken bonds, %d segments; within 5 deg of a hex row %.3f (uniform 0.167), "
          "mean angle from a row %.1f deg (uniform 15), mean angle from the y axis %.1f deg"
          % (a.run, len(mid), len(rows), np.mean(rows < 5.0), rows.mean(), from_y.mean()))


if __name__ == "__main__":
    main()
