"""The figures a summary.json names: line plots of CSV series and scatter maps of fields."""
import os

import numpy as np

from .csv_table import columns
from .plotting import plt


def series_figure(figs, directory, s):
    """x column against every y column of s["file"]; log axes as asked. Points that are
    not finite (or not positive on a log axis) are left out and counted in the caption."""
    cols = columns(os.path.join(directory, s["file"]), [s["x"]] + s["y"])
    x = cols[s["x"]]
    fig, ax = plt.subplots(figsize=(7.0, 4.3))
    dropped = 0
    for y_name in s["y"]:
        y = cols[y_name]
        ok = np.isfinite(x) & np.isfinite(y)
        if s["log_x"]:
            ok &= x > 0
        if s["log_y"]:
            ok &= y > 0
        dropped += int(np.count_nonzero(~ok))
        style = "o-" if np.count_nonzero(ok) <= 40 else "-"
        ax.plot(x[ok], y[ok], style, ms=3.5, lw=1.3, label=y_name)
    if s["log_x"]:
        ax.set_xscale("log")
    if s["log_y"]:
        ax.set_yscale("log")
    ax.set_xlabel(s["xlabel"] or s["x"])
    ax.set_ylabel(s["ylabel"] or (s["y"][0] if len(s["y"]) == 1 else ""))
    ax.set_title(s["title"] or s["name"], fontsize=11)
    ax.grid(True, which="both", alpha=0.3)
    if len(s["y"]) > 1:
        ax.legend(fontsize=8)
    fig.tight_layout()
    caption = f"{s['file']}: {s['x']} vs {', '.join(s['y'])}"
    if dropped:
        caption += f" ({dropped} non-finite or non-positive-on-log point(s) not drawn)"
    return figs.save(fig, "series_" + s["name"], s["title"] or s["name"], caption)


def _slice_3d(pts):
    """Indices of the points of a 3-D field near its mid plane z = (zmin+zmax)/2: within
    half a typical spacing (volume / n)^(1/3)."""
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    vol = np.prod(np.maximum(hi - lo, 1e-300))
    h = (vol / max(len(pts), 1)) ** (1.0 / 3.0)
    zmid = 0.5 * (lo[2] + hi[2])
    near = np.abs(pts[:, 2] - zmid)
    return np.nonzero(near <= max(0.5 * h, near.min() * (1 + 1e-9)))[0], zmid


def _size_markers(fig, ax, xy):
    """Marker side = 0.95 of the mean point spacing sqrt(area / n), in points at the axes'
    final data scale (equal aspect)."""
    if len(xy) < 2:
        return
    span = np.maximum(np.ptp(xy, axis=0), 1e-300)
    spacing = np.sqrt(span[0] * span[1] / len(xy)) if min(span) > 1e-299 else max(span) / len(xy)
    ax.apply_aspect()
    bb = ax.get_position()
    x0, x1 = ax.get_xlim()
    scale = bb.width * fig.get_figwidth() * 72 / (x1 - x0)  # points per metre
    for coll in ax.collections:
        if coll.get_label() != "not finite":
            coll.set_sizes([max((0.95 * spacing * scale) ** 2, 1.0)])


def field_figure(figs, directory, fl):
    """One scatter map per column over the x, y points of the CSV (3-D: the points near the
    mid plane z = const). A column that changes sign (a difference, an error) gets a
    diverging colour map centred on zero."""
    path = os.path.join(directory, fl["file"])
    probe = columns(path, ["x", "y"] + fl["columns"])
    has_z = "z" in probe
    pts = np.column_stack([probe["x"], probe["y"]] + ([probe["z"]] if has_z else []))
    sel = np.arange(len(pts))
    where = ""
    if has_z and len(pts):
        sel, zmid = _slice_3d(pts)
        where = f" (slice z = {zmid:.4g} m, {len(sel)} of {len(pts)} points)"
    ncol = len(fl["columns"])
    span = np.ptp(pts[:, 0]) if len(pts) else 1.0
    aspect = (np.ptp(pts[:, 1]) / span) if len(pts) and span > 0 else 1.0
    w = 4.2
    fig, axes = plt.subplots(1, ncol, figsize=(w * ncol, max(2.6, min(w * aspect + 0.8, 9))),
                             squeeze=False)
    for ax, c in zip(axes[0], fl["columns"]):
        v = probe[c][sel]
        ok = np.isfinite(v)
        vv = v[ok]
        if len(vv) and vv.min() < 0 < vv.max():
            m = np.abs(vv).max()
            kw = {"cmap": "RdBu_r", "vmin": -m, "vmax": m}
        else:
            kw = {"cmap": "viridis"}
        sc = ax.scatter(pts[sel, 0][ok], pts[sel, 1][ok], c=vv, s=6, marker="s", linewidths=0,
                        **kw)
        if np.count_nonzero(~ok):
            ax.scatter(pts[sel, 0][~ok], pts[sel, 1][~ok], c="k", marker="x", s=10,
                       label="not finite")
            ax.legend(fontsize=7, loc="upper right")
        ax.set_aspect("equal")
        ax.set_title(f"{c} [{fl['unit']}]" if fl["unit"] else c, fontsize=10)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        fig.colorbar(sc, ax=ax, shrink=0.8)
    fig.suptitle(fl["title"] or fl["name"], fontsize=11)
    fig.tight_layout()
    for ax in axes[0]:  # squares of the points' mean spacing, so the map is filled
        _size_markers(fig, ax, pts[sel, :2])
    return figs.save(fig, "field_" + fl["name"], fl["title"] or fl["name"],
                     f"{fl['file']}: {', '.join(fl['columns'])}{where}")
