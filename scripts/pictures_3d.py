#!/usr/bin/python3
"""3-D pictures of a run's fracture with ParaView (pvbatch under a private Xvfb).

Usage: pictures_3d.py RUN.h5 [--out DIR] [--at T ...]

Writes DIR/NAME_<frame>_fracture.png and DIR/NAME_<frame>_clip.png for each time T (default:
every frame); see scripts/render_3d.py for what they show. Each has a title (the case name,
what is shown, the time in microseconds, the frame) and a labelled colour bar (damage [-],
0 to 1). DIR defaults to the run's folder.
"""
import argparse
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import pv_display  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("--out", default=None)
    ap.add_argument("--at", type=float, nargs="*", default=[])
    args = ap.parse_args()
    xmf = os.path.splitext(os.path.abspath(args.run))[0] + ".xmf"
    if not os.path.isfile(xmf):
        print("pictures_3d.py: %s not found (every run writes NAME.xmf beside NAME.h5)" % xmf)
        return 4
    pv = pv_display.pvbatch()
    if pv is None:
        print("pictures_3d.py: pvbatch not found (apt-get install paraview; scripts/setup.sh)")
        return 4
    out = args.out or os.path.dirname(xmf)
    os.makedirs(out, exist_ok=True)
    prefix = os.path.join(out, os.path.splitext(os.path.basename(xmf))[0])
    with pv_display.private_display() as env:
        r = subprocess.run([pv, os.path.join(HERE, "render_3d.py"), xmf, prefix] +
                           [repr(t) for t in args.at], env=env)
    return r.returncode


if __name__ == "__main__":
    sys.exit(main())
