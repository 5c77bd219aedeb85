#!/usr/bin/python3
"""ctest "report.layout": the figures of a run report, inspected as matplotlib figures before
they are saved (the renderer is imported and its Figures.save intercepted).

`pmfrag run` on the tiny 2-D and 3-D cases of tests/report/cases/, then every snapshot of
each run is drawn and checked:
- layout: every visible text (the suptitle, panel titles, axis labels, tick labels) lies
  inside the canvas, the suptitle overlaps no panel's title or axes, and no two panels'
  titles or axis labels overlap;
- the force panel at t = 0 (the lattice at rest: |F| is round-off) is drawn in one colour
  and says "forces at round-off"; a loaded frame is colour-mapped. The rule's scale, the
  bond force scale, is checked against max |F(r)| of the bond laws sampled on a grid.

    test_report_layout.py PMFRAG_EXE CASES_DIR WORK_DIR

The renderer is the source tree's report/ unless PMFRAG_REPORT_DIR names another folder.
"""
import os
import shutil
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.environ.get("PMFRAG_REPORT_DIR")
                or os.path.join(HERE, "..", "..", "report"))
from pmfrag_report import run_pictures  # noqa: E402
from pmfrag_report.run_file import RunFile  # noqa: E402

FAILS = []


def expect(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        FAILS.append(what)


class Capture:
    """Figures.save stand-in: checks the figure and keeps what the test needs."""

    def __init__(self):
        self.saved = []

    def save(self, fig, name, title, caption=""):
        fig.canvas.draw()
        r = fig.canvas.get_renderer()
        w, h = fig.canvas.get_width_height()
        texts, panels = [], []
        for ax in fig.axes:
            if not ax.get_visible():
                continue
            own = [t for t in (ax.title, ax.xaxis.label, ax.yaxis.label) if t.get_text()]
            ticks = []  # the labels of ticks in the view (the others are not drawn)
            for axis in (ax.xaxis, ax.yaxis):
                lo, hi = sorted(axis.get_view_interval())
                ticks += [t.label1 for t in axis.get_major_ticks()
                          if t.label1.get_visible() and t.label1.get_text()
                          and lo - 1e-12 * (hi - lo) <= t.get_loc() <= hi + 1e-12 * (hi - lo)]
            texts += [(t.get_text(), t.get_window_extent(r)) for t in own + ticks]
            panels.append((ax, [(t.get_text(), t.get_window_extent(r)) for t in own]))
        sup = fig._suptitle
        self.saved.append({"name": name, "caption": caption, "fig": fig, "size": (w, h),
                           "texts": texts, "panels": panels,
                           "suptitle": (sup.get_text(), sup.get_window_extent(r)) if sup else None,
                           "renderer": r})
        return {"src": name, "title": title, "caption": caption}


def inside(bb, w, h, tol=0.5):
    return bb.x0 >= -tol and bb.y0 >= -tol and bb.x1 <= w + tol and bb.y1 <= h + tol


def check_layout(s):
    w, h = s["size"]
    out = [t for t, bb in s["texts"] if not inside(bb, w, h)]
    expect(not out, f"{s['name']}: every text inside the {w}x{h} canvas {out[:4]}")
    sup_text, sup_bb = s["suptitle"]
    hits = []
    for ax, own in s["panels"]:
        for t, bb in own:
            if bb.overlaps(sup_bb):
                hits.append(t)
        if ax.get_window_extent(s["renderer"]).overlaps(sup_bb):
            hits.append("axes box")
    expect(inside(sup_bb, w, h) and not hits,
           f"{s['name']}: the suptitle is inside the canvas and overlaps nothing {hits[:3]}")
    clashes = []
    for a in range(len(s["panels"])):
        for b in range(a + 1, len(s["panels"])):
            for ta, ba in s["panels"][a][1]:
                for tb, bbb in s["panels"][b][1]:
                    if ba.overlaps(bbb):
                        clashes.append((ta, tb))
    expect(not clashes, f"{s['name']}: no title or axis label of one panel on another's "
           f"{clashes[:3]}")


def force_panel(s):
    for ax, own in s["panels"]:
        if ax.get_title().startswith("|F|"):
            return ax
    return None


def peak_force_sampled(run):
    """max |F(r)| of the bond laws over [rest length, min(break length, 3 rest)] on a grid."""
    best = 0.0
    for G, H, p, q, rb, r0 in zip(run.bond_G, run.bond_H, run.bond_p, run.bond_q,
                                  run.bond_break, run.f["lattice/bond_classes/rest_length"][...]):
        if not (G > 0 and H > 0):
            continue
        r = np.linspace(r0, min(rb, 3 * r0), 200001)
        best = max(best, float(np.max(np.abs(-G / r ** p + H / r ** q))))
    return best


def check_run(pmfrag, case, work):
    name = os.path.splitext(os.path.basename(case))[0]
    d = os.path.join(work, name)
    r = subprocess.run([pmfrag, "run", case, "--out", d, "--overwrite", "--no-progress"],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    expect(r.returncode == 0, f"{name}: pmfrag run exit 0 {r.stderr[-400:]}")
    run = RunFile(os.path.join(d, name + ".h5"))
    cap = Capture()
    for k in range(len(run.frame_names)):
        run_pictures.snapshot_figure(cap, run, k, name)
    for s in cap.saved:
        check_layout(s)

    scale = run_pictures.bond_force_scale(run)
    sampled = peak_force_sampled(run)
    expect(abs(scale - sampled) <= 1e-6 * sampled,
           f"{name}: bond force scale {scale:.6g} N == sampled max |F(r)| {sampled:.6g} N")
    f0 = np.linalg.norm(run.frame(0)["forces"], axis=1).max()
    expect(f0 < 1e-9 * scale, f"{name}: t = 0 is at rest (max |F| {f0:.3g} N)")
    ax0 = force_panel(cap.saved[0])
    cols = ax0.collections[-1].get_facecolors() if ax0 is not None else []
    expect(ax0 is not None and "round-off" in ax0.get_title()
           and len(np.unique(np.round(cols, 6), axis=0)) == 1
           and "forces at round-off" in cap.saved[0]["caption"],
           f"{name}: t = 0 force panel in one colour, 'forces at round-off' "
           f"({ax0.get_title() if ax0 else 'no force panel'!r})")
    loaded = [s for s, k in zip(cap.saved, range(len(cap.saved)))
              if np.linalg.norm(run.frame(k)["forces"], axis=1).max() >= 1e-9 * scale]
    expect(loaded and all("round-off" not in force_panel(s).get_title() for s in loaded),
           f"{name}: the {len(loaded)} loaded frames are colour-mapped")
    run.close()


def main():
    pmfrag, cases, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    for case in ("report_2d.toml", "report_3d.toml"):
        check_run(pmfrag, os.path.join(cases, case), work)
    print(f"{len(FAILS)} failure(s)")
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
