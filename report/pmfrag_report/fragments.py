"""The fragment section of a run report: `pmfrag fragments RUN.h5 --at T` (pm/run/
run_fragments.cpp, doc/fragments.md: two-edge-connected pieces, debris below 2 particles, all
phases) at the run's frames, read back from the CSVs it writes (NAME_fragments.csv,
NAME_passing.csv); the passing curve of the last frame with the Rosin-Rammler and
Gates-Gaudin-Schuhmann fits when there are enough sizes, the fragment count and the largest
piece's mass fraction against time, and a table of the last frame.

The analysis is pmfrag's own (the executable is $PMFRAG_EXE, which `pmfrag report` sets, else
`pmfrag` on PATH); without it the section says it was not computed."""
import math
import os
import shutil
import subprocess

import numpy as np
from matplotlib.ticker import MaxNLocator

from .csv_table import columns
from .errors import ReportError
from .plotting import plt

MAX_FRAMES = 40      # frames analysed for the history (evenly spread, first and last kept)
FIT_MIN_SIZES = 6    # distinct sizes with FIT_LO < passing < FIT_HI needed to show a fit
FIT_LO, FIT_HI = 0.05, 0.95


def pmfrag_executable():
    exe = os.environ.get("PMFRAG_EXE") or shutil.which("pmfrag")
    return exe if exe and os.access(exe, os.X_OK) else None


def analyse(exe, run_path, time, out_dir):
    """pmfrag fragments at the last frame at or before `time`: dict of the pieces and the
    passing curve (from the CSVs it writes into out_dir)."""
    r = subprocess.run([exe, "fragments", run_path, "--at", repr(float(time)), "--out", out_dir],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        raise ReportError(f"pmfrag fragments {os.path.basename(run_path)} --at {time:.6g} "
                          f"failed (exit {r.returncode}): {r.stderr.strip()[-400:]}")
    stem = os.path.splitext(os.path.basename(run_path))[0]
    frag_csv = os.path.join(out_dir, stem + "_fragments.csv")
    pass_csv = os.path.join(out_dir, stem + "_passing.csv")
    fr = columns(frag_csv, ["particles", "mass_kg", "size_m", "debris"])
    ps = columns(pass_csv, ["size_m", "passing_mass_fraction"])
    return summarise(fr, ps, time, frag_csv, pass_csv)


def summarise(fr, ps, time, frag_csv="", pass_csv="", dim=None):
    """The numbers of one analysis from its two CSV tables (doc/fragments.md)."""
    mass, size, n = fr["mass_kg"], fr["size_m"], fr["particles"]
    total = float(mass.sum())
    big = fr["debris"] == 0
    # the original size: the equivalent diameter of all particles; a piece's size scales as
    # (its particles)^(1/dim), so any piece gives it (the largest, to the most digits)
    k = int(np.argmax(n)) if len(n) else 0
    if dim is None:
        dim = 2 if "z_m" not in fr else 3
    original = float(size[k] * (n.sum() / n[k]) ** (1.0 / dim)) if len(n) else math.nan
    return {"time": time, "count": int(np.count_nonzero(big)),
            "debris": int(np.count_nonzero(~big)),
            "largest": float(mass.max() / total) if total > 0 else math.nan,
            "original": original,
            "t10": 100.0 * float(mass[size <= original / 10 * (1 + 1e-9)].sum()) / total
            if total > 0 else math.nan,
            "p50": passing_size(ps, 0.5), "p80": passing_size(ps, 0.8),
            "d": ps["size_m"], "P": ps["passing_mass_fraction"],
            "frag_csv": frag_csv, "pass_csv": pass_csv}


def passing_size(ps, fraction):
    """The smallest size at which the (step) passing curve reaches fraction."""
    d, p = ps["size_m"], ps["passing_mass_fraction"]
    ok = np.nonzero(p >= fraction * (1 - 1e-12))[0]
    return float(d[ok[0]]) if len(ok) else (float(d[-1]) if len(d) else math.nan)


def fits(d, P):
    """Rosin-Rammler P = 1 - exp(-(d/d63)^n) and Gates-Gaudin-Schuhmann P = (d/dmax)^m,
    least squares in their linearised forms over the points with FIT_LO < P < FIT_HI.
    Returns (points, rr, ggs): rr = (d63, n, r^2), ggs = (dmax, m, r^2), or None when fewer
    than FIT_MIN_SIZES distinct sizes are in range (a fit through a handful of steps says
    nothing about the distribution and extrapolates wildly)."""
    ok = (P > FIT_LO) & (P < FIT_HI)
    k = len(np.unique(d[ok]))
    if k < FIT_MIN_SIZES:
        return k, None, None
    x = np.log(d[ok])

    def line(y):
        b, a = np.polyfit(x, y, 1)
        res = y - (a + b * x)
        r2 = 1 - float(res @ res) / float(((y - y.mean()) ** 2).sum())
        return a, b, r2
    a1, b1, r1 = line(np.log(-np.log(1 - P[ok])))
    a2, b2, r2 = line(np.log(P[ok]))
    return k, (math.exp(-a1 / b1), b1, r1), (math.exp(-a2 / b2), b2, r2)


def fit_rows(last):
    """Table rows of the fits of the last analysis, with the rule and its warnings."""
    k, rr, ggs = fits(last["d"], last["P"])
    rule = (f"needs {FIT_MIN_SIZES} distinct sizes with {FIT_LO:.0%} < passing < {FIT_HI:.0%}")
    if rr is None:
        msg = f"not fitted: only {k} size{'' if k == 1 else 's'} ({rule})"
        return [("Rosin-Rammler", msg), ("Gates-Gaudin-Schuhmann", msg)], (k, None, None)
    rows = []
    for name, (scale, expo, r2), sym, esym in (("Rosin-Rammler", rr, "d63", "n"),
                                              ("Gates-Gaudin-Schuhmann", ggs, "dmax", "m")):
        txt = f"{sym} = {scale:.4g} m, {esym} = {expo:.4g}, r^2 = {r2:.3f} ({k} sizes; {rule})"
        if scale > last["original"]:
            txt += (f"; WARNING: {sym} is beyond the specimen size {last['original']:.4g} m "
                    "(an extrapolation, not a size of this run)")
        rows.append((name, txt))
    return rows, (k, rr, ggs)


def passing_figure(figs, label, last, fitted):
    k, rr, ggs = fitted
    fig, ax = plt.subplots(figsize=(7.0, 4.3), layout="constrained")
    d, P = last["d"], last["P"]
    ax.step(d, 100 * P, where="post", lw=1.5, label=f"passing ({len(d)} sizes)")
    ax.plot(d, 100 * P, "o", ms=3, color="C0")
    if rr is not None:
        dd = np.geomspace(d.min(), d.max(), 200)
        ax.plot(dd, 100 * (1 - np.exp(-(dd / rr[0]) ** rr[1])), "--", lw=1.1,
                label=f"Rosin-Rammler d63 = {rr[0]:.3g} m, n = {rr[1]:.3g}")
        ax.plot(dd, 100 * np.minimum((dd / ggs[0]) ** ggs[1], 1), ":", lw=1.3,
                label=f"GGS dmax = {ggs[0]:.3g} m, m = {ggs[1]:.3g}")
    ax.axvline(last["original"] / 10, color="0.5", lw=0.8, ls="-.",
               label=f"original size / 10 (t10 = {last['t10']:.3g} %)")
    ax.set_xscale("log")
    ax.set_ylim(0, 102)
    ax.set_xlabel("fragment size (equivalent diameter) [m]")
    ax.set_ylabel("mass passing [%]")
    ax.set_title(f"{label}: passing curve at t = {last['time']:.4g} s", fontsize=11)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    cap = ("cumulative mass fraction in pieces of at most a size (pmfrag fragments, two-edge "
           "rule, all phases, debris included) at the last frame; "
           + ("fits drawn" if rr is not None else
              f"no fit drawn: only {k} sizes with {FIT_LO:.0%} < passing < {FIT_HI:.0%} "
              f"(a fit needs {FIT_MIN_SIZES})"))
    return figs.save(fig, f"{label}_passing", f"{label}: passing curve", cap)


def history_figure(figs, label, hist):
    t = np.array([h["time"] for h in hist])
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7.0, 5.2), sharex=True, layout="constrained")
    a1.plot(t * 1e6, [h["count"] for h in hist], "o-", ms=3.5, lw=1.3)
    a1.set_ylabel("fragments [-]")
    a1.set_title(f"{label}: fragment count and largest piece against time", fontsize=11)
    a2.plot(t * 1e6, [100 * h["largest"] for h in hist], "s-", ms=3.5, lw=1.3, color="C1")
    a2.set_ylabel("largest fragment [% of mass]")
    a2.set_xlabel("t [µs]")
    a1.yaxis.set_major_locator(MaxNLocator(integer=True))
    for a in (a1, a2):
        a.grid(True, alpha=0.3)
    return figs.save(fig, f"{label}_fragments_time", f"{label}: fragments against time",
                     f"pmfrag fragments at {len(hist)} frames: pieces of 2 or more particles "
                     "(debris not counted) and the largest piece's share of the mass")


def section(doc, figs, run, label, group):
    """Adds the fragment table and figures of one run to doc; returns a note when not done."""
    exe = pmfrag_executable()
    if exe is None:
        return ("fragments not computed: no pmfrag executable (pmfrag report sets PMFRAG_EXE; "
                "or put pmfrag on PATH)")
    nf = len(run.frame_names)
    if nf == 0:
        return "fragments not computed: the run file has no frame"
    ks = np.unique(np.round(np.linspace(0, nf - 1, min(nf, MAX_FRAMES))).astype(int))
    out_dir = os.path.join(figs.folder, os.pardir, "fragments")
    out_dir = os.path.normpath(out_dir)
    os.makedirs(out_dir, exist_ok=True)
    hist = [analyse(exe, run.path, float(run.frame_times[k]), out_dir) for k in ks]
    last = hist[-1]  # its CSVs stay in out_dir (written last), linked from the table
    rows, fitted = fit_rows(last)
    rel = os.path.relpath(out_dir, doc.report_dir).replace(os.sep, "/")
    table = [("time [s]", f"{last['time']:.6g} (last frame)"),
             ("fragments (2 or more particles)", str(last["count"])),
             ("debris pieces (1 particle)", str(last["debris"])),
             ("largest fragment [% of mass]", f"{100 * last['largest']:.4g}"),
             ("original size [m]", f"{last['original']:.4g}"),
             ("P50 [m]", f"{last['p50']:.4g}"), ("P80 [m]", f"{last['p80']:.4g}"),
             ("t10 [%] (mass passing original size / 10)", f"{last['t10']:.4g}")] + rows
    table.append(("tables", f"{rel}/{os.path.basename(last['frag_csv'])}, "
                  f"{rel}/{os.path.basename(last['pass_csv'])} (in the Files list)"))
    doc.extra_files += [last["frag_csv"], last["pass_csv"]]
    doc.tables.append((f"Fragments of {label} (pmfrag fragments: two-edge rule, all phases)",
                       ["quantity", "value"], table))
    doc.add_figures(group, [passing_figure(figs, label, last, fitted),
                            history_figure(figs, label, hist)])
    return None
