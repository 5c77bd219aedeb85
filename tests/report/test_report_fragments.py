#!/usr/bin/python3
"""ctest "report.fragments": the fragment section of a run report.

`pmfrag run` on cases/fragments_2d.toml (the tiny notched strip pulled apart into 3
pieces), `pmfrag report` on its directory; the section's table must give what `pmfrag fragments RUN.h5` prints for the last
frame (fragment and debris counts, largest fraction, t10, original size) and name the
passing and history figures, whose axes are labelled with units (log x on the passing
curve). The fit rule, on analytic passing curves: a Rosin-Rammler curve sampled at 20 sizes
gives back its d63 and n (and the GGS fit its own), 5 sizes in 5-95 % are "not fitted:
only 5 sizes", a characteristic size beyond the specimen carries a warning.

    test_report_fragments.py PMFRAG_EXE CASES_DIR WORK_DIR
"""
import html
import math
import os
import re
import shutil
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.environ.get("PMFRAG_REPORT_DIR")
                or os.path.join(HERE, "..", "..", "report"))
from pmfrag_report import fragments  # noqa: E402

FAILS = []


def expect(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        FAILS.append(what)


def run(cmd):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


class Capture:
    def __init__(self):
        self.figs = {}

    def save(self, fig, name, title, caption=""):
        self.figs[name] = fig
        return {"src": name, "title": title, "caption": caption}


def check_fit_rule():
    d63, n = 0.01, 1.3
    d = np.geomspace(1e-3, 0.05, 20)
    P = 1 - np.exp(-(d / d63) ** n)
    k, rr, ggs = fragments.fits(d, P)
    inside = int(np.count_nonzero((P > 0.05) & (P < 0.95)))
    expect(k == inside and rr is not None and abs(rr[0] / d63 - 1) < 1e-9
           and abs(rr[1] / n - 1) < 1e-9 and rr[2] > 1 - 1e-12,
           f"Rosin-Rammler curve at {k} sizes: d63 {rr[0] if rr else None} == {d63}, n == {n}")
    m, dmax = 0.7, 0.04
    Pg = (d / dmax) ** m
    Pg = np.minimum(Pg, 1)
    _, _, g = fragments.fits(d, Pg)
    expect(g is not None and abs(g[0] / dmax - 1) < 1e-9 and abs(g[1] / m - 1) < 1e-9,
           f"GGS curve: dmax {g[0] if g else None} == {dmax}, m == {m}")
    few = np.array([0.002, 0.004, 0.008, 0.016, 0.03, 0.05])
    Pf = np.array([0.1, 0.2, 0.4, 0.6, 0.9, 1.0])  # 5 inside (0.05, 0.95), the last is 1
    last = {"d": few, "P": Pf, "original": 0.05}
    rows, fitted = fragments.fit_rows(last)
    expect(fitted[1] is None and all("not fitted: only 5 sizes" in v for _, v in rows),
           f"5 sizes in range: not fitted ({rows[0][1]})")
    big = {"d": d, "P": 1 - np.exp(-(d / 1.96) ** 0.5), "original": 0.05}
    rows, fitted = fragments.fit_rows(big)
    expect(fitted[1] is not None and "WARNING: d63 is beyond the specimen size" in rows[0][1],
           f"d63 = {fitted[1][0] if fitted[1] else None:.3g} m for a 0.05 m specimen warned")


def main():
    pmfrag, cases, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    check_fit_rule()

    d = os.path.join(work, "fragments_2d")
    r = run([pmfrag, "run", os.path.join(cases, "fragments_2d.toml"), "--out", d, "--no-progress"])
    expect(r.returncode == 0, f"pmfrag run exit 0 {r.stderr[-300:]}")
    r = run([pmfrag, "report", d])
    expect(r.returncode == 0, f"pmfrag report exit 0 {r.stderr[-800:]}")
    with open(os.path.join(d, "report", "report.html")) as f:
        page = f.read()
    r = run([pmfrag, "fragments", os.path.join(d, "fragments_2d.h5"), "--out",
             os.path.join(work, "direct")])
    out = r.stdout
    num = r"([-+0-9.e]+)"
    count, debris = map(int, re.search(r"(\d+) fragments and (\d+) debris", out).groups())
    largest = float(re.search(r"largest fragment " + num, out).group(1))
    original = float(re.search(r"original " + num + " m", out).group(1))
    t10 = float(re.search(r"t10 = " + num, out).group(1))
    sec = re.search(r"<h3>Fragments of fragments_2d.*?</table>", page, re.S)
    expect(sec is not None, "the run report has a fragment table")
    if sec is None:
        return 1
    cells = dict(re.findall(r"<tr><td>(.*?)</td><td>(.*?)</td></tr>", sec.group(0)))
    cells = {html.unescape(k): html.unescape(v) for k, v in cells.items()}

    def close(key, want):
        got = float(cells[key].split()[0])
        return math.isclose(got, want, rel_tol=2e-3)
    expect(int(cells["fragments (2 or more particles)"]) == count and count >= 2,
           f"fragment count {cells['fragments (2 or more particles)']} == pmfrag fragments {count}")
    expect(int(cells["debris pieces (1 particle)"]) == debris, f"debris {debris}")
    expect(close("largest fragment [% of mass]", largest), f"largest {largest} %")
    expect(close("original size [m]", original), f"original size {original} m")
    expect(close("t10 [%] (mass passing original size / 10)", t10) if t10 > 0
           else float(cells["t10 [%] (mass passing original size / 10)"]) == 0, f"t10 {t10} %")
    fit = cells["Rosin-Rammler"]
    expect(fit.startswith("not fitted: only") or "sizes; needs 6" in fit,
           f"the fit row states the rule ({fit})")
    for png in ("fragments_2d_passing.png", "fragments_2d_fragments_time.png"):
        expect(f"figures/{png}" in page and os.path.exists(os.path.join(d, "report", "figures", png)),
               f"figure {png}")
    expect('<a href="fragments/fragments_2d_passing.csv">' in page
           and '<a href="fragments/fragments_2d_fragments.csv">' in page,
           "the fragment and passing tables are linked")

    # the figures' axes, drawn in process from the CSVs pmfrag fragments wrote
    frag = os.path.join(work, "direct", "fragments_2d_fragments.csv")
    ps = os.path.join(work, "direct", "fragments_2d_passing.csv")
    from pmfrag_report.csv_table import read_csv
    last = fragments.summarise(read_csv(frag), read_csv(ps), 2e-5)
    cap = Capture()
    fragments.passing_figure(cap, "x", last, fragments.fit_rows(last)[1])
    fragments.history_figure(cap, "x", [dict(last, time=0.0), last])
    ax = cap.figs["x_passing"].axes[0]
    expect(ax.get_xscale() == "log" and ax.get_xlabel().endswith("[m]")
           and ax.get_ylabel() == "mass passing [%]", f"passing axes: log x, labelled "
           f"({ax.get_xlabel()!r}, {ax.get_ylabel()!r})")
    a1, a2 = cap.figs["x_fragments_time"].axes
    expect(a2.get_xlabel() == "t [µs]" and a1.get_ylabel() and "[% of mass]" in a2.get_ylabel(),
           "history axes labelled with units")
    print(f"{len(FAILS)} failure(s)")
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
