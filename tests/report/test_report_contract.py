#!/usr/bin/python3
"""ctest "report.contract": the summary.json of validation::write_summary itself (written by
report_summary_sample) has the same keys at every level as the renderer fixture's
(make_fixture.py), and `pmfrag report` renders it: the writer's checks (pass, fail, +inf),
its log-axis series, field and run picture (time null: the last frame) appear in the page,
every link resolves and the Markdown references the same PNGs.

    test_report_contract.py PMFRAG_EXE SAMPLE_EXE CASES_DIR WORK_DIR
"""
import json
import os
import shutil
import subprocess
import sys

import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_page  # noqa: E402
import make_fixture  # noqa: E402

FAILS = []


def expect(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        FAILS.append(what)


def keys(j, path=""):
    """Set of key paths of a JSON value (list entries merged)."""
    out = set()
    if isinstance(j, dict):
        for k, v in j.items():
            out.add(path + "/" + k)
            out |= keys(v, path + "/" + k)
    elif isinstance(j, list):
        for v in j:
            out |= keys(v, path + "[]")
    return out


def main():
    pmfrag, sample, cases, work = sys.argv[1:5]
    shutil.rmtree(work, ignore_errors=True)
    d = os.path.join(work, "sample")
    r = subprocess.run([pmfrag, "run", os.path.join(cases, "report_2d.toml"), "--out", d,
                        "--no-progress"], capture_output=True, text=True)
    expect(r.returncode == 0, "tiny run to picture")
    r = subprocess.run([sample, d, "report_2d.h5"], capture_output=True, text=True)
    expect(r.returncode == 0, f"write_summary sample exit 0 {r.stderr}")
    with open(os.path.join(d, "summary.json")) as f:
        written = json.load(f)
    fixture = make_fixture.make(os.path.join(work, "fixture"), "x.h5")
    kw, kf = keys(written), keys(fixture)
    expect(kw == kf, "the fixture has exactly the writer's keys"
           + ("" if kw == kf else f" (writer only {sorted(kw - kf)}, fixture only {sorted(kf - kw)})"))
    expect(written["checks"][2]["value"] == "inf" and written["runs"][0]["time"] is None,
           "writer: +inf as \"inf\", no run time as null")

    r = subprocess.run([pmfrag, "report", d], capture_output=True, text=True)
    expect(r.returncode == 0, f"pmfrag report exit 0 {r.stderr[-800:]}")
    html_path = os.path.join(d, "report", "report.html")
    with open(html_path) as f:
        page = f.read()
    expect("1 of 3 checks pass" in page and page.count('<tr class="fail">') == 2,
           "verdict: 1 of 3 pass, 2 rows fail")
    expect('<td class="num">inf</td>' in page, "+inf value shown as inf")
    err5 = written["checks"][1]["error"]
    expect(f"{err5:.3g}" in page, f"the writer's error {err5:.3g} shown")
    expect("Figures: sweeps" in page and "Figures: fields" in page and "Figures: runs" in page,
           "figure groups of the writer")
    with h5py.File(os.path.join(d, "report_2d.h5"), "r") as f:
        last = sorted(f["frames"])[-1]
    parser, problems = check_page.static_links(html_path)
    srcs = [i["src"] for i in parser.imgs]
    expect(any(s.endswith(f"_frame{last}.png") for s in srcs), "time null: the last frame pictured")
    expect(len(srcs) == 1 + 1 + 4, f"{len(srcs)} figures == 1 series + 1 field + 4 run pictures")
    expect(not problems, f"every link resolves {problems}")
    md_srcs, missing = check_page.markdown_images(os.path.join(d, "report", "report.md"))
    expect(md_srcs == srcs and not missing, "Markdown references the same PNGs")
    print(f"{len(FAILS)} failure(s)")
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
