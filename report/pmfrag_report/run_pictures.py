"""Pictures of a run file: particle snapshots coloured by phase, damage and force magnitude
with the intact bonds drawn as line segments (broken bonds are absent; their current
midpoints are marked red on the damage panel), probe force histories, the energy ledger and
the break count over time. 3-D runs are drawn as the three mid-plane slices (particles
within r0 of x, y or z = mid of the initial bounding box)."""
import os

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.cm import ScalarMappable
from matplotlib.colors import BoundaryNorm, ListedColormap

from .plotting import plt

PANEL_IN = 4.2          # smallest panel width [in]
PX_PER_R0 = 5           # pixels per r0 across a panel (at 100 dpi), up to the widest panel
WIDE_PANEL_IN = 5.5     # 2-D panels wider than this are stacked (one column) not side by side
MAX_BOND_LINES = 400000  # above this the bonds are not drawn (the picture would be a smear)
PLANES = (("x", "y", 2), ("x", "z", 1), ("y", "z", 0))  # (horizontal, vertical, normal axis)


def _broken_pairs(run, intact):
    """(i, j) rows of the creation bonds not in this frame's intact list."""
    if intact is None or len(run.bonds) == 0:
        return np.zeros((0, 2), np.int64)
    n = np.int64(run.n)
    all_keys = run.bonds[:, 0].astype(np.int64) * n + run.bonds[:, 1].astype(np.int64)
    kept = intact[:, 0].astype(np.int64) * n + intact[:, 1].astype(np.int64)
    gone = ~np.isin(all_keys, kept, assume_unique=True)
    return run.bonds[gone, :2].astype(np.int64)


def _marker_area(ax, fig, xy, r0, dim):
    """Scatter marker area [pt^2] for a disc of diameter 0.9 r0 (2-D; 0.55 r0 in 3-D, where
    a slice holds two BCC layers whose projections are 0.82 r0 apart) at the axes' scale."""
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    pad = r0
    span = np.maximum(hi - lo + 2 * pad, 1e-300)
    bb = ax.get_position()
    w_pt = bb.width * fig.get_figwidth() * 72
    h_pt = bb.height * fig.get_figheight() * 72
    scale = min(w_pt / span[0], h_pt / span[1])  # points per metre with equal aspect
    return max(((0.9 if dim == 2 else 0.55) * r0 * scale) ** 2, 0.3), lo - pad, hi + pad


ROUND_OFF = 1e-9  # forces below this fraction of the bond force scale are round-off


def bond_force_scale(run):
    """The largest force a bond of the run can carry [N]: over the bond classes with G, H
    > 0, |F(r)| of F(r) = -G/r^p + H/r^q at the attractive peak r* = (q H / (p G))^(1/(q-p))
    or at the break length if that comes first. 0 when the file has no such class."""
    best = 0.0
    for G, H, p, q, rb in zip(run.bond_G, run.bond_H, run.bond_p, run.bond_q, run.bond_break):
        if not (G > 0 and H > 0 and q > p):
            continue
        r = (q * H / (p * G)) ** (1.0 / (q - p))
        if np.isfinite(rb) and 0 < rb < r:
            r = rb
        best = max(best, abs(-G / r ** p + H / r ** q))
    return best


def force_round_off(run, fr):
    """(at round-off, max |F| of the frame, scale): the frame's forces are round-off when
    the largest |F| is below ROUND_OFF x the bond force scale (bond_force_scale; without
    bond classes, the largest |F| of any frame of the run)."""
    f = np.linalg.norm(fr["forces"], axis=1)
    top = float(f.max()) if len(f) else 0.0
    scale = bond_force_scale(run)
    if scale <= 0:
        scale = run.max_force()
    return top < ROUND_OFF * scale, top, scale


def _colouring(run, fr, kind, idx, round_off=False):
    if kind == "phase":
        m = max(len(run.phase_names), 1)
        cmap = ListedColormap(plt.get_cmap("tab10").colors[:max(m, 2)])
        return run.phase[idx], {"cmap": cmap, "norm": BoundaryNorm(np.arange(-0.5, m + 0.5), cmap.N)}
    if kind == "damage":
        return fr["damage"][idx], {"cmap": "inferno_r", "vmin": 0.0, "vmax": 1.0}
    if round_off:  # one colour: a colour map of 1e-9 N noise would show a pattern of nothing
        return None, {"color": "0.72"}
    f = np.linalg.norm(fr["forces"][idx], axis=1)
    top = float(np.percentile(f, 99)) if len(f) else 1.0
    return f, {"cmap": "viridis", "vmin": 0.0, "vmax": top if top > 0 else 1.0}


def _draw(ax, fig, run, fr, kind, idx, axes2, broken, round_off=False):
    """One panel: particles idx projected on axes2 = (a, b), bonds between them. Returns
    the particles' scatter and their points, whose disc size is set once the figure's
    layout is final (_size_discs)."""
    x = fr["positions"]
    xy = x[idx][:, axes2]
    s, lo, hi = _marker_area(ax, fig, xy, run.r0, run.dim)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    # equal scales by widening the data limits, not shrinking the box: constrained layout
    # (snapshot_figure) then places the labels of the box it laid out
    ax.set_aspect("equal", adjustable="datalim")
    inside = np.zeros(run.n, bool)
    inside[idx] = True
    bonds = fr["intact_bonds"]
    if bonds is not None and 0 < len(bonds) <= MAX_BOND_LINES:
        b = bonds[inside[bonds[:, 0]] & inside[bonds[:, 1]]]
        segs = np.stack([x[b[:, 0]][:, axes2], x[b[:, 1]][:, axes2]], axis=1)
        ax.add_collection(LineCollection(segs, colors="0.55", linewidths=0.25, zorder=1))
    c, kw = _colouring(run, fr, kind, idx, round_off)
    if c is None:
        sc = ax.scatter(xy[:, 0], xy[:, 1], s=s, linewidths=0, zorder=2, **kw)
    else:
        sc = ax.scatter(xy[:, 0], xy[:, 1], c=c, s=s, linewidths=0, zorder=2, **kw)
    if kind == "damage" and len(broken):
        b = broken[inside[broken[:, 0]] & inside[broken[:, 1]]]
        mid = 0.5 * (x[b[:, 0]] + x[b[:, 1]])[:, axes2]
        ax.scatter(mid[:, 0], mid[:, 1], c="red", s=max(s * 0.25, 0.5), linewidths=0, zorder=3)
    if kind == "phase":
        cb = fig.colorbar(sc, ax=ax, shrink=0.75, ticks=np.arange(len(run.phase_names)))
        cb.ax.set_yticklabels(run.phase_names, fontsize=7)
    elif c is not None:
        cb = fig.colorbar(sc, ax=ax, shrink=0.75)
        cb.ax.tick_params(labelsize=7)
    else:  # a one-colour bar keeps this panel as wide as the others
        cb = fig.colorbar(ScalarMappable(cmap=ListedColormap([kw["color"]])), ax=ax,
                          shrink=0.75, ticks=[])
        cb.set_label("round-off", fontsize=7)
        ax.text(0.5, 0.5, "forces at round-off", transform=ax.transAxes, ha="center",
                va="center", fontsize=9, zorder=4,
                bbox={"boxstyle": "round", "fc": "white", "ec": "0.5", "alpha": 0.9})
    ax.tick_params(labelsize=7)
    return sc, xy


def _size_discs(fig, panels, run):
    """Disc sizes for the final axes boxes (the layout and the colour bars moved them). Two
    layout passes: the first widens the data limits to equal scales, which can lengthen
    the tick labels the layout made room for; the second lays out those."""
    fig.draw_without_rendering()
    fig.draw_without_rendering()
    for ax, sc, xy in panels:
        ax.apply_aspect()
        s2, _, _ = _marker_area(ax, fig, xy, run.r0, run.dim)
        sc.set_sizes([s2])


KINDS = (("phase", "phase"), ("damage", "damage [-] (red: broken bonds)"),
         ("force", "|F| [N] (scale to 99th pct)"))


def snapshot_figure(figs, run, k, label):
    fr = run.frame(k)
    kinds = [kd for kd in KINDS if kd[0] != "force" or fr["forces"] is not None]
    round_off, f_top, f_scale = (force_round_off(run, fr) if fr["forces"] is not None
                                 else (False, 0.0, 0.0))
    broken = _broken_pairs(run, fr["intact_bonds"])
    lo, hi = run.x0.min(axis=0), run.x0.max(axis=0)
    ext = np.maximum(hi - lo, run.r0)
    if run.dim == 2:
        rows = [((0, 1), np.arange(run.n), "")]
    else:
        mid = 0.5 * (lo + hi)
        rows = []
        for a, b, nrm in PLANES:
            idx = np.nonzero(np.abs(run.x0[:, nrm] - mid[nrm]) <= run.r0)[0]
            rows.append(((["xyz".index(a), "xyz".index(b)]), idx,
                         f"{a}{b} slice, |{'xyz'[nrm]} - {mid[nrm]:.4g}| <= r0"))
    # panel width: about PX_PER_R0 pixels per r0 across the specimen (+1 in for the colour
    # bar and labels), so a large lattice is not drawn at a pixel per particle
    pw = float(np.clip(ext.max() / run.r0 * PX_PER_R0 / 100 + 1.0, PANEL_IN, 8.0))
    stacked = run.dim == 2 and pw > WIDE_PANEL_IN
    if not stacked:
        pw = min(pw, WIDE_PANEL_IN)
    aspects = [ext[list(ax2)[1]] / ext[list(ax2)[0]] for ax2, _, _ in rows]
    if stacked:  # one column: phase, damage, force one below the other
        h = [min(max((pw - 1.8) * a, 1.6), 8.0) + 0.7 for a in aspects] * len(kinds)
    else:
        h = [min(max(0.85 * pw * a, 1.6), 8.0) + 0.5 for a in aspects]
    nr, nc = (len(kinds), 1) if stacked else (len(rows), len(kinds))
    # constrained layout places the suptitle, panel titles, colour bars and the axis labels
    # inside the canvas without overlaps (fixed margins cut the bottom label and put the
    # suptitle on the first panel's title)
    fig, axes = plt.subplots(nr, nc, figsize=(pw * nc, sum(h) + 0.4), squeeze=False,
                             gridspec_kw={"height_ratios": h}, layout="constrained")
    fig.get_layout_engine().set(w_pad=0.04, h_pad=0.06, wspace=0.02, hspace=0.04)
    panels = []
    for r, (ax2, idx, where) in enumerate(rows):
        for c, (kind, ktitle) in enumerate(kinds):
            ax = axes[c][0] if stacked else axes[r][c]
            if len(idx) == 0:
                ax.set_axis_off()
                continue
            ro = kind == "force" and round_off
            sc, xy = _draw(ax, fig, run, fr, kind, idx, list(ax2), broken, ro)
            panels.append((ax, sc, xy))
            names = "xyz"
            ax.set_xlabel(f"{names[ax2[0]]} [m]", fontsize=8)
            ax.set_ylabel(f"{names[ax2[1]]} [m]", fontsize=8)
            if ro:
                ktitle = f"|F| [N]: forces at round-off (max {f_top:.2g} N)"
            ax.set_title(ktitle + (f"\n{where}" if where else ""), fontsize=8.5)
    intact = len(fr["intact_bonds"]) if fr["intact_bonds"] is not None else None
    fig.suptitle(f"{label}: t = {fr['time']:.4g} s (step {fr['step']}, frame {fr['name']})",
                 fontsize=11)
    _size_discs(fig, panels, run)
    cap = (f"{label}, t = {fr['time']:.6g} s: {run.n} particles"
           + (f", {intact} intact bonds, {len(broken)} broken" if intact is not None else "")
           + ("; 3-D: mid-plane slices of the initial positions" if run.dim == 3 else ""))
    if round_off:
        cap += (f"; forces at round-off: max |F| = {f_top:.3g} N is below {ROUND_OFF:g} x "
                f"the bond force scale {f_scale:.3g} N, drawn in one colour")
    return figs.save(fig, f"{label}_frame{fr['name']}", f"{label} at t = {fr['time']:.4g} s", cap)


def _time_axis(run):
    return run.series.get("time")


def probe_figure(figs, run, label):
    """Fx, Fy (, Fz) of every probe over time (series columns NAME_fx, ...)."""
    t = _time_axis(run)
    comps = [c for c in "xyz"[:run.dim]]
    probes = sorted({c[:-3] for c in run.series if c[-3:] in ("_fx", "_fy", "_fz")})
    if t is None or not probes:
        return None
    fig, axes = plt.subplots(1, len(comps), figsize=(4.6 * len(comps), 3.6), squeeze=False)
    for ax, d in zip(axes[0], comps):
        for p in probes:
            ax.plot(t, run.series[f"{p}_f{d}"], lw=1.2, label=p)
        ax.set_xlabel("t [s]")
        ax.set_ylabel(f"F{d} [N]")
        ax.set_title(f"probe force F{d}", fontsize=10)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    return figs.save(fig, f"{label}_probes", f"{label}: probe forces",
                     f"{label}: force on each probe ({', '.join(probes)}) from the series")


LEDGER = ("kinetic", "bond", "contact", "broken", "work", "residual")


def energy_figure(figs, run, label):
    """The energy ledger over time: kinetic, bond, contact, broken (carried off by broken
    bonds), boundary work and the residual kinetic+bond+contact+broken-work-initial [J]."""
    t = _time_axis(run)
    cols = [c for c in LEDGER if c in run.series]
    if t is None or not cols:
        return None
    fig, ax = plt.subplots(figsize=(7.0, 4.2))
    for c in cols:
        ax.plot(t, run.series[c], lw=1.3, ls="--" if c == "residual" else "-", label=c)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("energy [J]")
    ax.set_title(f"{label}: energy ledger", fontsize=11)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return figs.save(fig, f"{label}_energy", f"{label}: energy ledger",
                     "residual = kinetic + bond + contact + broken - work - initial energy")


def breaks_figure(figs, run, label):
    """Broken bonds over time: the series column and the cumulative count of /breaks."""
    t = _time_axis(run)
    fig, ax = plt.subplots(figsize=(7.0, 3.8))
    drawn = False
    if t is not None and "broken_bonds" in run.series:
        ax.plot(t, run.series["broken_bonds"], lw=1.5, label="series broken_bonds")
        drawn = True
    if len(run.break_times):
        bt = np.sort(run.break_times)
        ax.step(bt, np.arange(1, len(bt) + 1), where="post", lw=1.0, ls="--",
                label="/breaks events (cumulative)")
        drawn = True
    if not drawn:
        plt.close(fig)
        return None
    ax.set_xlabel("t [s]")
    ax.set_ylabel("broken bonds")
    ax.set_title(f"{label}: break count", fontsize=11)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return figs.save(fig, f"{label}_breaks", f"{label}: broken bonds over time",
                     f"{len(run.break_times)} break events in the file")


def run_facts(run):
    """(name, value) rows describing the run file."""
    rows = [("file", os.path.basename(run.path)), ("dimension", f"{run.dim}-D"), ("particles", str(run.n)),
            ("r0 [m]", f"{run.r0:.6g}"), ("dt [s]", f"{run.dt:.6g}"),
            ("bonds at creation", str(len(run.bonds))), ("frames", str(len(run.frame_names)))]
    if len(run.frame_times):
        rows.append(("frame times [s]", ", ".join(f"{t:.4g}" for t in run.frame_times[:12])
                     + (" ..." if len(run.frame_times) > 12 else "")))
    rows.append(("break events", str(len(run.break_times))))
    s = run.series
    if "time" in s and len(s["time"]):
        rows.append(("series rows", f"{len(s['time'])} (t = {s['time'][0]:.4g} .. {s['time'][-1]:.4g} s)"))
        if "residual" in s:
            scale = max(float(np.max(np.abs(s[c]))) for c in ("kinetic", "bond", "contact",
                                                                 "broken", "work") if c in s)
            res = float(np.max(np.abs(s["residual"])))
            rel = f" = {res / scale:.3g} of the largest ledger entry" if scale > 0 else ""
            rows.append(("max |energy residual| [J]", f"{res:.4g}{rel}"))
        for c in ("kinetic", "bond", "work"):
            if c in s:
                rows.append((f"final {c} energy [J]", f"{s[c][-1]:.6g}"))
    return rows


def pictures(figs, run, label, shots, all_frames=False):
    """The figures of one run: a snapshot per (snapshot label, time) of shots, or, when
    all_frames, a spread of up to 6 frames (2-D) or 4 (3-D: nine panels each) including the
    first and last; then the histories once, under label. Two shots of the same frame
    give one snapshot."""
    out = []
    max_frames = 6 if run.dim == 2 else 4
    nf = len(run.frame_names)
    if nf:
        if all_frames:
            ks = np.unique(np.round(np.linspace(0, nf - 1, min(nf, max_frames))).astype(int))
            out += [snapshot_figure(figs, run, int(k), label) for k in ks]
        else:
            done = set()
            for shot_label, time in shots:
                k = run.frame_at(time)
                if k not in done:
                    done.add(k)
                    out.append(snapshot_figure(figs, run, k, shot_label))
    for make in (probe_figure, energy_figure, breaks_figure):
        f = make(figs, run, label)
        if f is not None:
            out.append(f)
    return out
