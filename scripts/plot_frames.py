#!/usr/bin/python3
"""Draws the frames of a pmfrag run (2-D) as PNG pictures coloured by damage or phase.

Usage: plot_frames.py RUN.h5 [--out DIR] [--colour damage|phase|speed]
"""
import argparse
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("--out", default=None, help="folder for the PNGs (default: next to the run)")
    ap.add_argument("--colour", default="damage", choices=["damage", "phase", "speed"])
    args = ap.parse_args()
    out = args.out or os.path.dirname(os.path.abspath(args.run))
    os.makedirs(out, exist_ok=True)
    stem = os.path.splitext(os.path.basename(args.run))[0]
    with h5py.File(args.run, "r") as f:
        if f["lattice"].attrs["dim"] != 2:
            raise SystemExit("plot_frames.py draws 2-D runs only")
        phase = f["lattice/phase"][...]
        names = sorted(f["frames"].keys())
        for name in names:
            fr = f["frames"][name]
            x = fr["positions"][...]
            if args.colour == "damage":
                c, cmap, vmax = fr["damage"][...], "inferno_r", 1.0
            elif args.colour == "phase":
                c, cmap, vmax = phase, "tab10", 9
            else:
                c, cmap, vmax = np.linalg.norm(fr["velocities"][...], axis=1), "viridis", None
            fig, ax = plt.subplots(figsize=(7, 7))
            sc = ax.scatter(x[:, 0], x[:, 1], c=c, s=1.5, cmap=cmap, vmin=0, vmax=vmax, linewidths=0)
            ax.set_aspect("equal")
            ax.set_title(f"{stem}  t = {fr.attrs['time']:.3e} s  ({args.colour})")
            ax.set_xlabel("x [m]")
            ax.set_ylabel("y [m]")
            fig.colorbar(sc, ax=ax, shrink=0.7)
            path = os.path.join(out, f"{stem}_{name}_{args.colour}.png")
            fig.savefig(path, dpi=110)
            plt.close(fig)
            print(path)


if __name__ == "__main__":
    main()
