#!/usr/bin/python3
"""ctest "report.runs": `pmfrag run` on a tiny 2-D and 3-D case, then `pmfrag report` on each
run directory; checks the report against the run file read independently with h5py (frames
pictured, broken bonds of the last frame, break events, probes), that the HTML's links and
the Markdown's images resolve to the same existing, non-blank PNGs, `pmfrag report RUN.h5`
(that run alone), and the exit codes of bad input (missing DIR 4, nothing to report 4, bad summary.json 4, no DIR 1).

    test_report_runs.py PMFRAG_EXE CASES_DIR WORK_DIR
"""
import html
import os
import platform
import re
import shutil
import subprocess
import sys
import time
import tomllib

import h5py
import matplotlib
import matplotlib.image as mpimg
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_page  # noqa: E402

FAILS = []


def expect(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        FAILS.append(what)


def run(cmd, **kw):
    t0 = time.monotonic()
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)
    return r, time.monotonic() - t0


def check_run_report(pmfrag, case, work):
    name = os.path.splitext(os.path.basename(case))[0]
    d = os.path.join(work, name)
    r, t_run = run([pmfrag, "run", case, "--out", d, "--overwrite", "--no-progress"])
    expect(r.returncode == 0, f"{name}: pmfrag run exit 0 ({t_run:.1f} s)" + ("" if r.returncode == 0 else r.stderr[-500:]))
    r, t_rep = run([pmfrag, "report", d])
    expect(r.returncode == 0, f"{name}: pmfrag report exit 0 ({t_rep:.1f} s)" + ("" if r.returncode == 0 else r.stderr[-800:]))
    html_path = os.path.join(d, "report", "report.html")
    md_path = os.path.join(d, "report", "report.md")
    expect(os.path.exists(html_path) and os.path.exists(md_path), f"{name}: report.html and .md")
    with open(html_path) as f:
        page = f.read()

    # what the report must show, from the run file itself
    with h5py.File(os.path.join(d, name + ".h5"), "r") as f:
        dim = int(f["lattice"].attrs["dim"])
        frames = sorted(f["frames"])
        last = f["frames"][frames[-1]]
        intact_last = int(last["intact_bonds"].shape[0])
        broken_last = int(f["lattice/bonds"].shape[0]) - intact_last
        t_last = float(last.attrs["time"])
        events = int(f["breaks/time"].shape[0])
        cols = [c.decode() for c in f["series/columns"][()]]
    expect(broken_last > 0, f"{name}: the case breaks bonds ({broken_last} at the end)")
    pictured = min(len(frames), 6 if dim == 2 else 4)
    parser, problems = check_page.static_links(html_path)
    srcs = [i["src"] for i in parser.imgs]
    snaps = [s for s in srcs if "_frame" in s]
    expect(len(snaps) == pictured, f"{name}: {len(snaps)} snapshots == {pictured} expected")
    expect(snaps[-1].endswith(f"_frame{frames[-1]}.png"), f"{name}: the last frame is pictured")
    for kind in ("probes", "energy", "breaks"):
        expect(any(s.endswith(f"_{kind}.png") for s in srcs), f"{name}: {kind} figure")
    expect(any(c.endswith("_fx") for c in cols), f"{name}: the case has probes")
    cap = f"t = {t_last:.6g} s: {{}} particles, {intact_last} intact bonds, {broken_last} broken"
    expect(re.search(re.escape(cap).replace(r"\{\}", r"\d+"), page) is not None,
           f"{name}: last snapshot caption says {intact_last} intact, {broken_last} broken")
    expect(f"<td>break events</td><td>{events}</td>" in page,
           f"{name}: run facts list {events} break events")
    if dim == 3:
        expect("mid-plane slices" in page, f"{name}: 3-D drawn as mid-plane slices")
    expect(not problems, f"{name}: every href/src resolves {problems}")
    # the inputs: the resolved case with numbers in their shortest round-trip form (no
    # 0.00020000000000000001), reading back to exactly the values stored in the run file
    with h5py.File(os.path.join(d, name + ".h5"), "r") as f:
        stored = f["meta/case_toml"][()].decode()
    shown = html.unescape(re.search(r'<h2 id="inputs">.*?<pre>(.*?)</pre>', page, re.S).group(1))
    noisy = re.findall(r"\d*\.\d*(?:0{8,}|9{8,})\d+(?:e[-+]?\d+)?", shown)
    expect(not noisy and re.findall(r"\d*\.\d*(?:0{8,}|9{8,})\d+", stored) != [],
           f"{name}: inputs without float noise (stored text has it; shown: {noisy[:3]})")
    # the reproduce block: the run's and the report's command lines, the revision and the
    # renderer's library versions
    with h5py.File(os.path.join(d, name + ".h5"), "r") as f:
        case_path = f["meta/case_path"][()].decode()
        build = f["meta/build_info"][()].decode()
    rev = re.search(r"revision ([^;\s]+)", build).group(1)
    block = re.search(r'<h2 id="reproduce">Reproduce</h2>\s*<pre>(.*?)</pre>(.*?)</table>',
                      page, re.S)
    expect(block is not None and html.unescape(block.group(1)).split("\n")
           == [f"pmfrag run {case_path} --out {d}", f"pmfrag report {d}"]
           and f"revision {rev}" in block.group(2)
           and f"<td>numpy</td><td>{np.__version__}</td>" in block.group(2)
           and f"<td>matplotlib</td><td>{matplotlib.__version__}</td>" in block.group(2)
           and f"<td>h5py</td><td>{h5py.__version__} (HDF5 {h5py.version.hdf5_version})" in block.group(2)
           and f"<td>Python</td><td>{platform.python_version()} (" in block.group(2),
           f"{name}: reproduce block with the run and report commands, revision {rev}, "
           "Python, numpy, matplotlib and h5py versions")
    with open(md_path) as f:
        expect("## Reproduce\n\n```sh\npmfrag run " in f.read(), f"{name}: Markdown reproduce block")
    expect(tomllib.loads(shown) == tomllib.loads(stored),
           f"{name}: the inputs shown read back to exactly the stored case")
    md_srcs, missing = check_page.markdown_images(md_path)
    expect(md_srcs == srcs and not missing, f"{name}: Markdown references the same PNGs")
    for s in srcs:
        pix = mpimg.imread(os.path.join(d, "report", s))[..., :3]
        expect(np.std(pix) > 0.02, f"{name}: {s} is not blank (std {np.std(pix):.3f})")
    return d, t_run, t_rep


def main():
    pmfrag, cases, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    d2, _, _ = check_run_report(pmfrag, os.path.join(cases, "report_2d.toml"), work)
    check_run_report(pmfrag, os.path.join(cases, "report_3d.toml"), work)

    # a run file instead of its folder: the report of that run alone, in DIR/NAME_report/
    run_file = os.path.join(d2, "report_2d.h5")
    r, _ = run([pmfrag, "report", run_file])
    single = os.path.join(d2, "report_2d_report", "report.html")
    expect(r.returncode == 0 and os.path.exists(single),
           f"report RUN.h5: exit {r.returncode} == 0, {single} written {r.stderr[-300:]}")
    if os.path.exists(single):
        with open(single) as f:
            expect("report_2d" in f.read(), "report RUN.h5: the page is that run's")
    not_run = os.path.join(work, "not_a_run.h5")
    with open(not_run, "w") as f:
        f.write("text\n")
    r, _ = run([pmfrag, "report", not_run])
    expect(r.returncode == 4 and "not a pmfrag run file" in r.stderr,
           f"report of a non-run .h5: exit {r.returncode} == 4 ({r.stderr.strip()})")

    # bad input: exit codes of pm/errors.hpp with a message naming the problem
    empty = os.path.join(work, "empty")
    os.makedirs(empty)
    for args, code, text in (([os.path.join(work, "missing")], 4, "no such directory"),
                             ([empty], 4, "neither a summary.json"),
                             ([], 1, "needs a directory"),
                             ([d2, "--colour"], 1, "unknown option")):
        r, _ = run([pmfrag, "report"] + args)
        expect(r.returncode == code and text in r.stderr,
               f"report {' '.join(args) or '(no DIR)'}: exit {r.returncode} == {code}, '{text}'")
    with open(os.path.join(empty, "summary.json"), "w") as f:
        f.write('{"schema": "pmfrag-report-1", "checks": [}\n')
    r, _ = run([pmfrag, "report", empty])
    expect(r.returncode == 4 and "summary.json:1:" in r.stderr and "not valid JSON" in r.stderr,
           f"bad summary.json: exit {r.returncode} == 4 with file:line ({r.stderr.strip()})")
    print(f"{len(FAILS)} failure(s)")
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
